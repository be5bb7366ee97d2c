"""Table 2's ablations of xDIO (Raychaudhuri et al., ICML 2021), as entries of their own
(``xdio-bench eval xdio-no-mi``, ...): xDIO's code (baselines/xdio.py) with one of its three
additions switched off, as CycleGAN (baselines/cyclegan.py) is with all three off."""

from __future__ import annotations

import dataclasses

from xdio_baselines.xdio import XDIO, XDIOConfig


def _ablation(entry_name: str, switch: str, doc: str) -> type[XDIO]:
    config_class = dataclasses.make_dataclass(
        f"XDIOConfig_{switch}", [(switch, bool, dataclasses.field(default=False))], bases=(XDIOConfig,)
    )
    return type(f"XDIO_{switch}", (XDIO,), {"name": entry_name, "config_class": config_class, "__doc__": doc})


XDIOWithoutAdaptation = _ablation(
    "xdio-no-adaptation", "inference_adaptation", "xDIO without inference-task adaptation (Table 2)."
)
XDIOWithoutMI = _ablation("xdio-no-mi", "mutual_information", "xDIO without the L_MI term (Table 2).")
XDIOWithoutTemporal = _ablation(
    "xdio-no-temporal", "temporal_preservation", "xDIO without temporal position preservation (Table 2)."
)
