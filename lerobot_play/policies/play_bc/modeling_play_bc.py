"""Play-BC: an unconditional recurrent play policy pi(a_t | s_0..s_t) trained on short windows of play.

``PlayBCPolicy`` is the LeRobot adapter (hidden state across ``select_action`` calls, ``reset``, the RAM
window data path, the loss); ``PlayBCNetwork`` is the pure network (stacked LSTM/GRU over the 19-D state,
then a mixture-of-discretized-logistics head per action dimension).

Training data path: the config asks ``lerobot-train`` for single frames (no delta indices). When the
trainer builds the policy it passes ``dataset_meta``; the policy then loads the state and action columns
into a :class:`~lerobot_play.policies.common.windows.FrameTable` (RAM, normalized once with the stock
``NormalizerProcessorStep`` and the same dataset stats the preprocessor uses) and, in ``forward``, cuts a
32-64-step window starting at each sampled frame's ``index``. Batches that already hold (B, T, D) windows
(plus an optional ``action_is_pad`` mask) are used as they are.
"""

from __future__ import annotations

from typing import Any, cast

import torch
from lerobot.policies.pretrained import PreTrainedPolicy
from safetensors import safe_open
from torch import Tensor, nn

from lerobot_play.datasets.features import ACTION
from lerobot_play.policies.common.config_type import check_config_type
from lerobot_play.policies.common.decoding import decode_step, decode_window, head_input_size
from lerobot_play.policies.common.discretized_logistic import (
    DiscretizedLogisticHead,
    DiscretizedLogisticMixture,
)
from lerobot_play.policies.common.input_skip import make_input_skip
from lerobot_play.policies.common.precision import recurrent_autocast
from lerobot_play.policies.common.recurrent import RecurrentCore, RecurrentState
from lerobot_play.policies.common.state_delta import PreviousState, StateDelta, fit_state_delta
from lerobot_play.policies.common.training_table import check_table_matches, load_frame_table
from lerobot_play.policies.common.windows import INDEX_KEY, PAD_MASK_KEY, FrameTable
from lerobot_play.policies.play_bc.configuration_play_bc import PlayBCConfig


class PlayBCPolicy(PreTrainedPolicy):
    """Play-BC as a LeRobot policy (type ``play_bc``).

    Args:
        config: the policy configuration (features filled in by ``make_policy``).
        dataset_stats: dataset statistics; used to normalize the RAM window table.
        dataset_meta: ``LeRobotDatasetMetadata`` of the training set; when given (``lerobot-train``),
            training windows are gathered from RAM by frame index. Absent at evaluation.
    """

    config_class = PlayBCConfig
    name = "play_bc"

    def __init__(
        self,
        config: PlayBCConfig,
        dataset_stats: dict[str, dict[str, Tensor]] | None = None,
        dataset_meta: Any | None = None,
        **kwargs: Any,
    ) -> None:
        check_config_type(PlayBCPolicy, config)
        super().__init__(config)
        config.validate_features()
        self.config = config
        self.model = PlayBCNetwork(config)
        self._table: FrameTable | None = None  # plain attribute: never in the state_dict
        if dataset_meta is not None:
            self._table = load_frame_table(config, dataset_meta, dataset_stats)
            fit_state_delta(self.model.delta, self._table, config.state_keys)
        self._rnn_state: RecurrentState | None = None
        self._previous = PreviousState()

    @property
    def frame_table(self) -> FrameTable | None:
        """The training set's columns in RAM, normalized, from which ``forward`` cuts its windows
        (``frame_table.windows(index, window_min_length, window_max_length)``); None when built without
        ``dataset_meta`` (a checkpoint loaded for acting)."""
        return self._table

    # ----------------------------------------------------------------------------------------- acting
    def reset(self) -> None:
        """Forget the recurrent state of every env (called by lerobot-eval at each rollout start)."""
        self._rnn_state = None
        self._previous.reset()

    def reset_envs(self, done: Tensor) -> None:
        """Zero the recurrent state of the envs where ``done`` (B,) is True, keep the others."""
        self._previous.reset_envs(done)
        if self._rnn_state is None:
            return
        keep = (~done.to(torch.bool)).to(self._rnn_state[0].dtype).view(1, -1, 1)  # (1, B, 1)
        self._rnn_state = tuple(s * keep.to(s.device) for s in self._rnn_state)

    @torch.no_grad()
    def predict_action_chunk(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        """One action per env as a chunk of length 1: (B, 1, A), normalized units. Advances the state.

        Args:
            batch: ``observation.state`` (B, 8) and ``observation.environment_state`` (B, 11), normalized
                by the preprocessor; other keys are ignored.
        """
        x = self._state_input(batch, window=False)  # (B, D)
        if self._rnn_state is None:
            self._rnn_state = self.model.core.initial_state(x.shape[0], x.device, x.dtype)
        elif self._rnn_state[0].shape[1] != x.shape[0]:
            raise ValueError(
                f"batch size changed from {self._rnn_state[0].shape[1]} to {x.shape[0]} envs without a "
                "reset(); call policy.reset() before acting on a new set of envs"
            )
        delta = self._previous.delta(self.model.delta, x)  # (B, D) or None
        dist, self._rnn_state = self.model.step(x, self._rnn_state, delta)
        action = dist.select(self.config.action_selection, self.config.temperature)  # (B, A)
        return action.unsqueeze(1)

    @torch.no_grad()
    def select_action(self, batch: dict[str, Tensor], **kwargs: Any) -> Tensor:
        """Next action (B, A) for a batch of envs, normalized units (the postprocessor unnormalizes)."""
        return self.predict_action_chunk(batch)[:, 0]

    # --------------------------------------------------------------------------------------- training
    def get_optim_params(self) -> Any:
        return self.parameters()

    @recurrent_autocast
    def forward(self, batch: dict[str, Tensor], reduction: str = "mean") -> tuple[Tensor, dict]:
        """Negative log-likelihood of the played actions over windows, padded steps excluded.

        Args:
            batch: either single frames with ``index`` (B,) (the lerobot-train path; windows are cut from
                the RAM table) or windows ``observation.state`` (B, T, 8), ``observation.environment_state``
                (B, T, 11), ``action`` (B, T, 8), optional ``action_is_pad`` (B, T) bool.
            reduction: ``"mean"`` (one scalar, mean over all real steps) or ``"none"`` (B,) per window.

        Returns:
            The loss (nats per step, summed over action dimensions) and logged scalars.
        """
        inputs, previous, actions, is_pad = self._training_windows(batch)  # (B,T,D), (B,D), (B,T,A), (B,T)
        dist = self.model(inputs, previous)  # over (B, T, A)
        valid = ~is_pad  # (B, T)
        nll = torch.where(valid, -dist.log_prob(actions).sum(dim=-1), 0.0)  # (B, T), padding -> 0
        steps_per_window = valid.sum(dim=1).to(nll.dtype)  # (B,)
        steps = steps_per_window.sum()
        loss = nll.sum() / steps.clamp_min(1.0)
        info = {
            "nll_per_dim": loss.item() / actions.shape[-1],
            "window_len": steps.item() / actions.shape[0],
        }
        if reduction == "none":
            return nll.sum(dim=1) / steps_per_window.clamp_min(1.0), info
        if reduction != "mean":
            raise ValueError(f"reduction must be 'mean' or 'none', got {reduction!r}")
        return loss, info

    def _training_windows(self, batch: dict[str, Tensor]) -> tuple[Tensor, Tensor, Tensor, Tensor]:
        """States (B, T, D), the state before each window (B, D), actions (B, T, A) and padding (B, T).

        A batch that already holds windows has no frame before them: its state change starts at zero.
        """
        device = self.model.device
        if batch[ACTION].dim() == 3:  # already windowed
            actions = batch[ACTION].to(device)
            is_pad = batch.get(PAD_MASK_KEY)
            if is_pad is None:
                is_pad = torch.zeros(actions.shape[:2], dtype=torch.bool, device=device)
            states = self._state_input(batch, window=True)
            return states, states[:, 0], actions, is_pad.to(device)
        if self._table is None:
            raise RuntimeError(
                "Play-BC got a batch of single frames but holds no window table: build it with "
                "dataset_meta (lerobot-train does) or pass (B, T, D) windows"
            )
        if INDEX_KEY not in batch:
            raise KeyError(f"Play-BC training batch needs the absolute frame index {INDEX_KEY!r}")
        cfg = self.config
        win = self._table.windows(batch[INDEX_KEY], cfg.window_min_length, cfg.window_max_length)
        check_table_matches(self.name, batch, {k: v[:, 0] for k, v in win.values.items()})
        windows = {key: v.to(device) for key, v in win.values.items()}
        previous = self._state_input({key: v.to(device) for key, v in win.previous.items()}, window=False)
        return self._state_input(windows, window=True), previous, windows[ACTION], win.is_pad.to(device)

    def _state_input(self, batch: dict[str, Tensor], window: bool) -> Tensor:
        """Concatenate the state inputs into (B, D) or (B, T, D), checking their widths."""
        ndim = 3 if window else 2
        parts = []
        for key, width in self.config.state_dims.items():
            if key not in batch:
                raise KeyError(f"Play-BC needs {key!r} in the batch; got keys {sorted(batch)}")
            value = batch[key]
            if value.dim() != ndim or value.shape[-1] != width:
                raise ValueError(
                    f"{key!r} has shape {tuple(value.shape)}; expected {'(B, T, ' if window else '(B, '}"
                    f"{width}) for this policy"
                )
            parts.append(value)
        x = torch.cat(parts, dim=-1).to(self.model.device, torch.float32)
        return x.clamp(-self.config.input_clip, self.config.input_clip)

    @classmethod
    def _load_as_safetensor(cls, model, model_file: str, map_location: str, strict: bool):
        """Refuse a checkpoint whose tensors do not fit this config's features, naming the tensor."""
        expected = model.state_dict()
        with safe_open(model_file, framework="pt") as f:
            for key in f.keys():  # noqa: SIM118 (safe_open has no __iter__)
                shape = tuple(f.get_slice(key).get_shape())
                if key in expected and tuple(expected[key].shape) != shape:
                    raise ValueError(
                        f"checkpoint {model_file} tensor {key!r} has shape {shape}, but a Play-BC built for "
                        f"state widths {model.config.state_dims} and action width {model.config.action_dim} "
                        f"needs {tuple(expected[key].shape)}: the data's dimensions differ from the checkpoint's"
                    )
        return super()._load_as_safetensor(model, model_file, map_location, strict)


class PlayBCNetwork(nn.Module):
    """State window -> recurrent core -> discretized-logistic mixture per action dimension.

    With ``state_delta_input`` the core reads ``[s_t, delta_t]`` and the head ``[h_t, delta_t]``; with
    ``input_skip_size`` the head also reads an MLP of the core's input.
    """

    def __init__(self, config: PlayBCConfig) -> None:
        super().__init__()
        delta_dim = config.state_delta_dim
        self.delta = StateDelta(config.state_dim, config.input_clip) if delta_dim else None
        core_input = config.state_dim + delta_dim
        self.core = RecurrentCore(
            core_input, config.decoder_hidden_size, config.decoder_num_layers, config.rnn_type
        )
        self.skip = make_input_skip(core_input, config.input_skip_size)
        self.head = DiscretizedLogisticHead(
            head_input_size(config.decoder_hidden_size, self.delta, self.skip),
            config.action_dim,
            config.num_mixture_components,
            num_bins=config.num_action_bins,
            log_scale_min=config.log_scale_min,
        )

    @property
    def device(self) -> torch.device:
        return self.head.proj.weight.device

    def forward(self, x: Tensor, previous: Tensor | None = None) -> DiscretizedLogisticMixture:
        """(B, T, D) normalized states -> mixture over (B, T, A), from a zero state at t = 0.

        ``previous`` (B, D) is the state before each window (for ``state_delta_input``; None: zero change
        at t = 0).
        """
        dist = decode_window(self.core, self.head, self.delta, x, x, previous, self.skip)
        return cast(DiscretizedLogisticMixture, dist)  # what a DiscretizedLogisticHead returns

    def step(
        self, x: Tensor, state: RecurrentState, delta: Tensor | None = None
    ) -> tuple[DiscretizedLogisticMixture, RecurrentState]:
        """(B, D) states of one step (and their state change (B, D)) -> mixture over (B, A), new state."""
        dist, state = decode_step(self.core, self.head, self.delta, x, delta, state, self.skip)
        return cast(DiscretizedLogisticMixture, dist), state  # what a DiscretizedLogisticHead returns
