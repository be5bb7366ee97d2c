"""Experiments as data: suites of runs (YAML), a run store, an executor (in-process or Ray), and
the results files, tables and figures built from what the store holds.

    suites   -- the paper's grids and a user's own, validated (pydantic) and expanded into runs
    store    -- one JSON file per finished run, keyed by (method, task, seed, settings hash)
    executor -- runs what the store lacks: in this process, or one Ray task per run
    collect  -- leaderboard results files built from the store (replaces ``merge``)
    report   -- docs/results.md, the figures and leaderboard/README.md from the entries
"""
