"""xDIO — Cross-domain Imitation from Observations (Raychaudhuri et al., ICML 2021), the paper's method.

Read top to bottom: config, data preparation, networks, the loss terms, Algorithm 1, the map.

ψ = Dec_A ∘ Enc_E maps expert body states to agent body states and φ = Dec_E ∘ Enc_A maps back,
both through one shared latent space Z. Learned from unpaired, unaligned state-only trajectories
of M proxy tasks in both domains (and the expert's demos of the inference tasks), with:

* adversarial transition matching (per proxy task j, discriminators D_A^j, D_E^j on (s, s')
  pairs; least-squares GAN; spectral normalisation): mapped expert transitions must look like
  agent transitions of the same task, and vice versa;
* cycle consistency in state space, ‖φ(ψ(s_E)) − s_E‖² + ‖ψ(φ(s_A)) − s_A‖² (weight λ1 = 2), and
  in latent space, ‖Enc_A(ψ(s_E)) − Enc_E(s_E)‖² + ‖Enc_E(φ(s_A)) − Enc_A(s_A)‖² (λ2);
* a mutual-information term (λ3): a per-task domain classifier q^j on latent transitions
  (z, z′) tells which domain they came from, and the encoders maximise its cross-entropy, so that
  Z carries the task, not the domain;
* temporal position preservation (λ4): estimators P_E^j, P_A^j pre-trained to predict
  γ^(H−t) (how far along its trajectory a state is), then
  ‖P_A^j(ψ(s_E)) − P_E^j(s_E)‖² + ‖P_E^j(φ(s_A)) − P_A^j(s_A)‖²;
* inference-task adaptation (λ5): the state cycle loss on the expert's inference states, and a
  latent position predictor P_z^T regressed onto P_E^T (a position estimator trained on the
  inference demos); ψ must keep P_z^T(Enc_A(ψ(s_E))) = P_E^T(s_E) on those demos.

Each of the last three parts is a switch (Table 2's ablations); with all three off this is the
CycleGAN baseline (baselines/cyclegan.py).

Where this file departs from the paper, or fills in what it leaves open (each also said where
it is set):
* learning rate 1e-3 dropped ×0.1 at 70 % of the steps instead of 1e-4 (see ``XDIOConfig``);
* Algorithm 1 loops over proxy tasks one after another; here every task's networks are updated
  in the same step, on the mean of their per-task losses (see ``XDIOTrainer``): the same
  objective, J times fewer optimiser steps, which on a CPU is what a fit costs;
* not fixed by the paper: the latent size (the larger body dimension), γ = 0.95, Adam's β1 = 0.5,
  leaky-ReLU activations, and how P_z enters ψ's loss (through the agent-side re-encoding
  Enc_A(ψ(s_E)), the only path from an inference state into the agent domain).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from xdio_baselines.common import LearnedMap, PerPair, grouped_mlp, mlp
from xdio_bench.methods import AlignmentProblem, StateMap
from xdio_bench.references import proxy_moments
from xdio_bench.seeding import SALT_XDIO, stream

# ---------------------------------------------------------------------------------------------
# Configuration
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FamilySizes:
    """The paper's per-family network widths (hidden layers)."""

    encoder: tuple[int, ...]  # Enc_E, Enc_A, and (mirrored) Dec_E, Dec_A
    discriminator: tuple[int, ...]  # D_A^j, D_E^j; the MI classifiers q^j use the same widths
    position: tuple[int, ...] = (200, 128)  # P_E^j, P_A^j, P_E^T
    latent_position: tuple[int, ...] = (64, 64)  # P_z^T


SIZES: dict[str, FamilySizes] = {
    "reacher": FamilySizes(encoder=(128, 64), discriminator=(128, 128)),
    "locomotion": FamilySizes(encoder=(512, 256), discriminator=(512, 256, 128)),
}


@dataclass
class XDIOConfig:
    """Hyperparameters; defaults are the paper's except where a comment says why not.

    The learning rate is 1e-3 dropped ×0.1 after ``lr_drop_at`` of the steps, not the paper's
    1e-4: the benchmark's budget is minutes on a CPU, and 1e-4 did not converge in it (the
    measurements: docs/baselines.md). ``learning_rate=1e-4, lr_drop_at=1.0`` is the paper's.

    ``steps`` counts iterations of Algorithm 1's outer loop: each visits every proxy task
    (discriminator, classifier and generator updates) and then takes the adaptation step.
    """

    steps: int = 2000
    batch_size: int = 64  # transitions per domain per proxy task
    learning_rate: float = 1e-3  # paper: 1e-4 (see the docstring)
    lr_drop_at: float = 0.7  # fraction of ``steps`` after which lr ×= lr_drop_factor
    lr_drop_factor: float = 0.1
    # β1 = 0.5, the usual GAN setting (the paper does not say; docs/baselines.md)
    adam_betas: tuple[float, float] = (0.5, 0.999)
    # Loss weights: λ1 (state cycle), λ2 (latent cycle), λ3 (MI), λ4 (temporal), λ5 (adaptation).
    lambda_cycle: float = 2.0
    lambda_latent: float = 1.0
    lambda_mi: float = 1.0
    lambda_position: float = 1.0
    lambda_adaptation: float = 1.0
    # The three ablation switches of Table 2.
    inference_adaptation: bool = True
    mutual_information: bool = True
    temporal_preservation: bool = True
    # Temporal position: target γ^(H−t), t = 0..H (H = the trajectory's last index), so the final
    # (goal-reaching) state is 1 and a state k steps before it γ^k. With γ = 0.95 the reacher
    # trajectories (13–31 steps) span ≈ 0.2..1, a well-conditioned regression target.
    gamma: float = 0.95
    position_pretrain_steps: int = 500  # per estimator group; a regression of a smooth target
    position_batch_size: int = 256
    latent_dim: int | None = None  # None: the larger body dimension (so Enc_E can be injective)
    family: str | None = None  # None: the problem's family picks the layer sizes
    log_every: int = 0  # >0: print the losses every so many steps


# Adam updates all of an optimiser's tensors with one call per operation instead of a Python loop
# over them. On the CPU each foreach op runs the same kernel on each tensor in turn, with the same
# scalar arithmetic, so the weights are the same bit for bit as the default loop's (tested:
# tests/test_baselines.py), and the shipped results stand.
FOREACH = True
# XDIOTrainer._update: differentiate the loss only for the parameters being updated.
ONLY_UPDATED_GRADIENTS = True


# ---------------------------------------------------------------------------------------------
# Data: standardised body states as transitions (s, s′) with their temporal position
# ---------------------------------------------------------------------------------------------


@dataclass
class TemporalPairs:
    """All (s_t, s_{t+1}) of one (domain, task) as a (n, 2, d) tensor, and γ^(H−t) of s_t, s_{t+1}."""

    pairs: torch.Tensor  # (n, 2, d), standardised body states
    position: torch.Tensor  # (n, 2)
    # The frozen position estimator's output on these states, once it is trained: P(s) of the
    # data never changes, so it is computed once instead of in every step.
    estimate: torch.Tensor | None = None

    @classmethod
    def from_trajectories(
        cls, trajectories: list[np.ndarray], mean: np.ndarray, std: np.ndarray, gamma: float
    ) -> TemporalPairs:
        pairs, position = [], []
        for traj in trajectories:
            s = (traj.astype(np.float64) - mean) / std
            h = len(s) - 1
            p = gamma ** (h - np.arange(len(s)))
            pairs.append(np.stack([s[:-1], s[1:]], axis=1))
            position.append(np.stack([p[:-1], p[1:]], axis=1))
        return cls(
            torch.as_tensor(np.concatenate(pairs), dtype=torch.float32),
            torch.as_tensor(np.concatenate(position), dtype=torch.float32),
        )

    def sample(self, rng: np.random.Generator, n: int) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor | None]:
        idx = torch.as_tensor(rng.integers(0, len(self.pairs), n))
        return self.pairs[idx], self.position[idx], None if self.estimate is None else self.estimate[idx]


# ---------------------------------------------------------------------------------------------
# Networks (the grouped building blocks, one group a task: baselines/common.py)
# ---------------------------------------------------------------------------------------------


class StateMapNets(nn.Module):
    """Enc_E, Dec_E, Enc_A, Dec_A around one latent space; ψ = Dec_A∘Enc_E, φ = Dec_E∘Enc_A."""

    def __init__(self, dim_e: int, dim_a: int, latent: int, hidden: Sequence[int]):
        super().__init__()
        self.enc_e, self.enc_a = mlp(dim_e, latent, hidden), mlp(dim_a, latent, hidden)
        self.dec_e, self.dec_a = mlp(latent, dim_e, hidden[::-1]), mlp(latent, dim_a, hidden[::-1])

    def psi(self, s_e: torch.Tensor) -> torch.Tensor:
        return self.dec_a(self.enc_e(s_e))

    def phi(self, s_a: torch.Tensor) -> torch.Tensor:
        return self.dec_e(self.enc_a(s_a))


def flat(pairs: torch.Tensor) -> torch.Tensor:
    """(G, B, 2, d) transitions -> (G, B, 2d): the input of a transition discriminator or classifier."""
    return pairs.flatten(-2)


def sample(
    transitions: list[TemporalPairs], rng: np.random.Generator, n: int
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor | None]:
    """A batch of ``n`` transitions from each of G (domain, task) sets: states (G, n, 2, d),
    true positions (G, n, 2) and, once estimators are trained, their estimates (G, n, 2, 1)."""
    batches = [t.sample(rng, n) for t in transitions]
    estimate = None if batches[0][2] is None else torch.stack([b[2] for b in batches])
    return torch.stack([b[0] for b in batches]), torch.stack([b[1] for b in batches]), estimate


def fit_position_estimators(
    transitions: list[TemporalPairs], hidden: Sequence[int], config: XDIOConfig, rng: np.random.Generator
) -> nn.Module:
    """Pre-train P for each of G (domain, task) sets at once: regress γ^(H−t) from the state
    (a state and its successor both count). Frozen afterwards."""
    dim = transitions[0].pairs.shape[-1]
    net = grouped_mlp(len(transitions), dim, 1, hidden)
    opt = torch.optim.Adam(net.parameters(), lr=1e-3, foreach=FOREACH)
    for _ in range(config.position_pretrain_steps):
        states, target, _ = sample(transitions, rng, config.position_batch_size // 2)
        loss = F.mse_loss(net(states.flatten(1, 2)), target.flatten(1, 2).unsqueeze(-1))
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
    net.requires_grad_(False)
    estimator = PerPair(net)
    with torch.no_grad():
        for g, t in enumerate(transitions):  # group g's network on its own data (all groups run; once)
            states = t.pairs.flatten(0, 1).expand(len(transitions), -1, -1)
            t.estimate = net(states)[g].unflatten(0, (len(t.pairs), 2))
    return estimator


# ---------------------------------------------------------------------------------------------
# The trainer: losses, and one iteration of Algorithm 1
# ---------------------------------------------------------------------------------------------


@dataclass
class ProxyBatch:
    s_e: torch.Tensor  # (J, B, 2, d_E) expert transitions of every proxy task
    s_a: torch.Tensor  # (J, B, 2, d_A) agent transitions (unpaired with s_e)
    p_e: torch.Tensor | None = None  # P_E^j(s_e), (J, B, 2, 1), when temporal preservation is on
    p_a: torch.Tensor | None = None  # P_A^j(s_a)


@dataclass
class InferenceBatch:
    s_e: torch.Tensor  # (T, B, 2, d_E) expert transitions of every inference task
    p_e: torch.Tensor | None = None  # P_E^T(s_e), (T, B, 2, 1)


class XDIOTrainer:
    """Holds every network and optimiser of one fit. ``generator_losses`` and
    ``adaptation_losses`` return the named loss terms that are switched on (tests check that an
    ablation removes its term); ``step`` is one iteration of Algorithm 1.

    Per-task networks are grouped (``GroupedLinear``): a batch holds B transitions of every proxy
    task, shape (J, B, 2, d), and task j's discriminator only ever sees task j's group. One
    update therefore steps every task's networks on the mean of their per-task losses — the
    paper's per-task loop taken for all tasks simultaneously rather than one after another.
    """

    def __init__(self, problem: AlignmentProblem, config: XDIOConfig, seed: int):
        self.config = cfg = config
        torch.manual_seed(seed)
        self.rng = stream(seed, SALT_XDIO)
        sizes = SIZES[cfg.family or problem.family]
        e_struct, a_struct = problem.expert_structure, problem.agent_structure
        self.dim_e, self.dim_a = e_struct.body_dim, a_struct.body_dim
        latent = cfg.latent_dim or max(self.dim_e, self.dim_a)

        # Inputs standardised with each domain's proxy moments; the map de-standardises.
        self.mean_e, self.std_e = proxy_moments(problem.expert_proxy, e_struct.body)
        self.mean_a, self.std_a = proxy_moments(problem.agent_proxy, a_struct.body)
        self.tasks = list(problem.proxy_splits)
        self.expert = [
            TemporalPairs.from_trajectories(
                problem.expert_body(problem.expert_proxy[j]), self.mean_e, self.std_e, cfg.gamma
            )
            for j in self.tasks
        ]
        self.agent = [
            TemporalPairs.from_trajectories(
                problem.agent_body(problem.agent_proxy[j]), self.mean_a, self.std_a, cfg.gamma
            )
            for j in self.tasks
        ]
        self.inference_tasks = list(problem.expert_inference)
        self.inference = [
            TemporalPairs.from_trajectories(
                problem.expert_body(problem.expert_inference[t]), self.mean_e, self.std_e, cfg.gamma
            )
            for t in self.inference_tasks
        ]
        n_tasks, n_inference = len(self.tasks), len(self.inference_tasks)

        self.nets = StateMapNets(self.dim_e, self.dim_a, latent, sizes.encoder)
        # Per proxy task: D_A^j judges agent transitions, D_E^j expert transitions.
        self.disc_a = grouped_mlp(n_tasks, 2 * self.dim_a, 1, sizes.discriminator, spectral=True)
        self.disc_e = grouped_mlp(n_tasks, 2 * self.dim_e, 1, sizes.discriminator, spectral=True)
        betas = cfg.adam_betas
        self.opt_g = torch.optim.Adam(self.nets.parameters(), lr=cfg.learning_rate, betas=betas, foreach=FOREACH)
        self.opt_d = torch.optim.Adam(
            [*self.disc_a.parameters(), *self.disc_e.parameters()], lr=cfg.learning_rate, betas=betas, foreach=FOREACH
        )
        self.optimisers = [self.opt_g, self.opt_d]

        if cfg.mutual_information:
            # q^j: logit of "this latent transition came from the agent domain".
            self.classifier = grouped_mlp(n_tasks, 2 * latent, 1, sizes.discriminator)
            self.opt_q = torch.optim.Adam(
                self.classifier.parameters(), lr=cfg.learning_rate, betas=betas, foreach=FOREACH
            )
            self.optimisers.append(self.opt_q)
        if cfg.temporal_preservation:
            self.pos_e = fit_position_estimators(self.expert, sizes.position, cfg, self.rng)
            self.pos_a = fit_position_estimators(self.agent, sizes.position, cfg, self.rng)
        if cfg.inference_adaptation:
            self.pos_inference = fit_position_estimators(self.inference, sizes.position, cfg, self.rng)
            self.latent_pos = PerPair(grouped_mlp(n_inference, latent, 1, sizes.latent_position))
            self.opt_pz = torch.optim.Adam(
                self.latent_pos.parameters(), lr=cfg.learning_rate, betas=betas, foreach=FOREACH
            )
            self.optimisers.append(self.opt_pz)
        self.iteration = 0

    # -- batches ------------------------------------------------------------------------------

    def proxy_batch(self) -> ProxyBatch:
        """(J, B, 2, d_E) expert and (J, B, 2, d_A) agent transitions, B per proxy task (unpaired)."""
        n = self.config.batch_size
        s_e, _, p_e = sample(self.expert, self.rng, n)
        s_a, _, p_a = sample(self.agent, self.rng, n)
        return ProxyBatch(s_e, s_a, p_e, p_a)

    def inference_batch(self) -> InferenceBatch:
        """(T, B, 2, d_E) expert transitions, B per inference task."""
        s_e, _, p_e = sample(self.inference, self.rng, self.config.batch_size)
        return InferenceBatch(s_e, p_e)

    # -- losses -------------------------------------------------------------------------------

    def discriminator_loss(self, batch: ProxyBatch) -> torch.Tensor:
        """LSGAN: real transitions -> 1, mapped ones -> 0 (every task's D^j on its own group)."""
        s_e, s_a = batch.s_e, batch.s_a
        with torch.no_grad():
            fake_a, fake_e = self.nets.psi(s_e), self.nets.phi(s_a)
        d_a, d_e = self.disc_a, self.disc_e
        return (
            ((d_a(flat(s_a)) - 1) ** 2).mean()
            + (d_a(flat(fake_a)) ** 2).mean()
            + ((d_e(flat(s_e)) - 1) ** 2).mean()
            + (d_e(flat(fake_e)) ** 2).mean()
        )

    def classifier_loss(self, batch: ProxyBatch) -> torch.Tensor:
        """q^j learns the domain of latent transitions (expert 0, agent 1)."""
        with torch.no_grad():
            z_e, z_a = self.nets.enc_e(batch.s_e), self.nets.enc_a(batch.s_a)
        return self._domain_cross_entropy(z_e, z_a)

    def _domain_cross_entropy(self, z_e: torch.Tensor, z_a: torch.Tensor) -> torch.Tensor:
        logit_e, logit_a = self.classifier(flat(z_e)), self.classifier(flat(z_a))
        return F.binary_cross_entropy_with_logits(
            logit_e, torch.zeros_like(logit_e)
        ) + F.binary_cross_entropy_with_logits(logit_a, torch.ones_like(logit_a))

    def generator_losses(self, batch: ProxyBatch) -> dict[str, torch.Tensor]:
        """The named, unweighted loss terms of ψ, φ on a proxy batch (only the switched-on ones)."""
        cfg, nets = self.config, self.nets
        s_e, s_a = batch.s_e, batch.s_a
        z_e, z_a = nets.enc_e(s_e), nets.enc_a(s_a)
        fake_a, fake_e = nets.dec_a(z_e), nets.dec_e(z_a)  # ψ(s_E), φ(s_A)
        z_fake_a, z_fake_e = nets.enc_a(fake_a), nets.enc_e(fake_e)  # Enc_A(ψ(s_E)), Enc_E(φ(s_A))
        losses = {
            # The generators want their mapped transitions judged real (LSGAN target 1).
            "adversarial": ((self.disc_a(flat(fake_a)) - 1) ** 2).mean()
            + ((self.disc_e(flat(fake_e)) - 1) ** 2).mean(),
            # φ(ψ(s_E)) = Dec_E(Enc_A(ψ(s_E))): reuse the latent of the mapped state.
            "cycle": F.mse_loss(nets.dec_e(z_fake_a), s_e) + F.mse_loss(nets.dec_a(z_fake_e), s_a),
            "latent": F.mse_loss(z_fake_a, z_e) + F.mse_loss(z_fake_e, z_a),
        }
        if cfg.mutual_information:
            # Domain confusion: the encoders maximise q^j's cross-entropy (the paper's L_MI).
            losses["mi"] = -self._domain_cross_entropy(z_e, z_a)
        if cfg.temporal_preservation:
            # P_E^j(s_E), P_A^j(s_A) of the data are precomputed (batch.p_e, batch.p_a).
            losses["position"] = F.mse_loss(self.pos_a(fake_a), batch.p_e) + F.mse_loss(self.pos_e(fake_e), batch.p_a)
        return losses

    def latent_position_loss(self, batch: InferenceBatch) -> torch.Tensor:
        """P_z^T learns the inference task's temporal position P_E^T(s_E) from the expert's latent."""
        with torch.no_grad():
            z = self.nets.enc_e(batch.s_e)
        return F.mse_loss(self.latent_pos(z), batch.p_e)

    def adaptation_losses(self, batch: InferenceBatch) -> dict[str, torch.Tensor]:
        """Inference tasks: the expert's inference states must survive the cycle, and their
        image in the agent domain must keep its temporal position (read through Z by P_z^T)."""
        fake_a = self.nets.psi(batch.s_e)
        z_fake_a = self.nets.enc_a(fake_a)
        return {
            "inference_cycle": F.mse_loss(self.nets.dec_e(z_fake_a), batch.s_e),
            "inference_position": F.mse_loss(self.latent_pos(z_fake_a), batch.p_e),
        }

    def weighted(self, losses: dict[str, torch.Tensor]) -> torch.Tensor:
        cfg = self.config
        weights = {
            "adversarial": 1.0,
            "cycle": cfg.lambda_cycle,
            "latent": cfg.lambda_latent,
            "mi": cfg.lambda_mi,
            "position": cfg.lambda_position,
            "inference_cycle": cfg.lambda_adaptation,
            "inference_position": cfg.lambda_adaptation,
        }
        return sum(weights[name] * value for name, value in losses.items())

    # -- Algorithm 1 --------------------------------------------------------------------------

    def _update(self, optimiser: torch.optim.Optimizer, loss: torch.Tensor) -> None:
        if not ONLY_UPDATED_GRADIENTS:
            optimiser.zero_grad(set_to_none=True)
            loss.backward()
            optimiser.step()
            return
        # Gradients of the updated networks only: ψ, φ's loss runs through the discriminators,
        # q^j and P_z^T, whose weight gradients loss.backward() would compute and the next
        # zero_grad discard. The gradients of the updated parameters are the same computation
        # (the same backward nodes, in the same order, summed in the same order), so bit for
        # bit the same (tested against loss.backward(): tests/test_baselines.py).
        params = [p for group in optimiser.param_groups for p in group["params"]]
        grads = torch.autograd.grad(loss, params, allow_unused=True)
        for p, g in zip(params, grads):
            p.grad = g  # None where unused, as after zero_grad + backward: Adam skips it
        optimiser.step()

    def step(self) -> dict[str, torch.Tensor]:
        """One iteration: the discriminators, then q^j, then ψ, φ (every proxy task at once); then
        P_z^T and the adaptation step of ψ, φ. Returns the generator's loss terms (for logging)."""
        cfg = self.config
        if self.iteration == int(cfg.lr_drop_at * cfg.steps):
            for opt in self.optimisers:
                for group in opt.param_groups:
                    group["lr"] *= cfg.lr_drop_factor
        batch = self.proxy_batch()
        self._update(self.opt_d, self.discriminator_loss(batch))
        if cfg.mutual_information:
            self._update(self.opt_q, self.classifier_loss(batch))
        losses = self.generator_losses(batch)
        self._update(self.opt_g, self.weighted(losses))
        if cfg.inference_adaptation:
            s_t = self.inference_batch()
            self._update(self.opt_pz, self.latent_position_loss(s_t))
            adaptation = self.adaptation_losses(s_t)
            self._update(self.opt_g, self.weighted(adaptation))
            losses.update(adaptation)
        self.iteration += 1
        return {k: v.detach() for k, v in losses.items()}

    def state_map(self) -> LearnedMap:
        return LearnedMap(self.nets.enc_e, self.nets.dec_a, self.mean_e, self.std_e, self.mean_a, self.std_a)


# ---------------------------------------------------------------------------------------------
# The method
# ---------------------------------------------------------------------------------------------


class XDIO:
    name = "xdio"
    config_class = XDIOConfig

    def __init__(self, config: XDIOConfig | None = None):
        self.config = config or self.config_class()

    def fit(self, problem: AlignmentProblem, *, seed: int) -> StateMap:
        torch.set_num_threads(1)  # small nets: one thread is fastest and reproducible
        trainer = XDIOTrainer(problem, self.config, seed)
        start = time.perf_counter()
        for i in range(self.config.steps):
            log = trainer.step()
            if self.config.log_every and (i + 1) % self.config.log_every == 0:
                terms = " ".join(f"{k}={float(v):.4f}" for k, v in log.items())
                print(f"[{self.name}] step {i + 1} ({time.perf_counter() - start:.0f}s) {terms}", flush=True)
        return trainer.state_map()
