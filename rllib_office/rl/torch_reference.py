"""A plain-torch SAC update of the same networks, batch and loss: the speed ceiling.

`rllib-office bench learner` times this beside the suite's RLlib learner. It mirrors RLlib's
continuous SAC loss (twin Huber critics, squashed Gaussian actor, learned temperature, polyak
targets) so the two do the same arithmetic; only the framework around it differs.
"""

from __future__ import annotations

import copy

import torch
from torch import nn

from rllib_office.rl.module import mlp

LOG_STD_MIN, LOG_STD_MAX = -20.0, 2.0  # RLlib's TorchSquashedGaussian clamps the same way


class TorchSAC:
    """Actor, twin critics, targets and temperature, each with its own Adam."""

    def __init__(
        self,
        obs_dim: int,
        act_dim: int,
        hidden: list[int],
        activation: str,
        lr: float,
        gamma: float,
        tau: float,
    ) -> None:
        def q_net() -> nn.Module:
            return nn.Sequential(mlp([obs_dim + act_dim, *hidden], activation), nn.Linear(hidden[-1], 1))

        self.actor = nn.Sequential(mlp([obs_dim, *hidden], activation), nn.Linear(hidden[-1], 2 * act_dim))
        self.q1, self.q2 = q_net(), q_net()
        self.q1_target, self.q2_target = copy.deepcopy(self.q1), copy.deepcopy(self.q2)
        self.log_alpha = torch.zeros(1, requires_grad=True)
        self.target_entropy = -float(act_dim)
        self.gamma, self.tau = gamma, tau
        self.opt_actor = torch.optim.Adam(self.actor.parameters(), lr=lr, eps=1e-7)
        self.opt_q1 = torch.optim.Adam(self.q1.parameters(), lr=lr, eps=1e-7)
        self.opt_q2 = torch.optim.Adam(self.q2.parameters(), lr=lr, eps=1e-7)
        self.opt_alpha = torch.optim.Adam([self.log_alpha], lr=lr, eps=1e-7)
        self.huber = nn.HuberLoss(delta=1.0)
        self._critic_params = [*self.q1.parameters(), *self.q2.parameters()]
        self._optimizers = (self.opt_q1, self.opt_q2, self.opt_actor, self.opt_alpha)

    def _sample(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        mean, log_std = self.actor(obs).chunk(2, dim=-1)
        std = log_std.clamp(LOG_STD_MIN, LOG_STD_MAX).exp()
        normal = torch.distributions.Normal(mean, std)
        u = normal.rsample()
        a = torch.tanh(u)
        logp = normal.log_prob(u).sum(-1) - torch.log(1 - a.pow(2) + 1e-6).sum(-1)
        return a, logp

    def update(self, b: dict[str, torch.Tensor]) -> None:
        """One gradient step of every part on a batch of obs, actions, rewards, new_obs, terminateds.

        As RLlib's SAC learner does it: all four losses from one forward pass (the actor's through
        the critics before they step), then every optimizer steps. And as the suite's learner
        does it (OfficeSACTorchLearner.compute_gradients), one backward pass of their sum: each
        loss reaches only its own optimizer's parameters.
        """
        obs, act, rew, nxt, done = b["obs"], b["actions"], b["rewards"], b["new_obs"], b["terminateds"]
        alpha = self.log_alpha.exp().detach()
        if bool(done.all()):  # nothing bootstraps: the target is r alone (the suite skips them too)
            target = rew
        else:
            with torch.no_grad():
                a_next, logp_next = self._sample(nxt)
                x_next = torch.cat([nxt, a_next], -1)
                q_next = torch.min(self.q1_target(x_next), self.q2_target(x_next)).squeeze(-1)
                target = rew + self.gamma * (1.0 - done) * (q_next - alpha * logp_next)
        x = torch.cat([obs, act], -1)
        critic_losses = [self.huber(q(x).squeeze(-1), target) for q in (self.q1, self.q2)]
        a_new, logp = self._sample(obs)
        x_new = torch.cat([obs, a_new], -1)
        for p in self._critic_params:
            p.requires_grad_(False)
        q_new = torch.min(self.q1(x_new), self.q2(x_new)).squeeze(-1)
        for p in self._critic_params:
            p.requires_grad_(True)
        actor_loss = (alpha * logp - q_new).mean()
        alpha_loss = -(self.log_alpha * (logp.detach() + self.target_entropy)).mean()
        for opt in self._optimizers:
            opt.zero_grad(set_to_none=True)
        (critic_losses[0] + critic_losses[1] + actor_loss + alpha_loss).backward()
        for opt in self._optimizers:
            opt.step()
        with torch.no_grad():
            for net, tgt in ((self.q1, self.q1_target), (self.q2, self.q2_target)):
                for p, tp in zip(net.parameters(), tgt.parameters(), strict=True):
                    tp.mul_(1.0 - self.tau).add_(p, alpha=self.tau)
