"""A plugin policy refuses the config of another policy type (e.g. a Play-BC checkpoint given to LMP)."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from lerobot.policies.pretrained import PreTrainedPolicy


def check_config_type(policy_class: type[PreTrainedPolicy], config: object) -> None:
    """Raise unless ``config`` is a ``policy_class.config_class``; called first by each policy's ``__init__``.

    ``from_pretrained`` builds the policy from the checkpoint's own config, so ``LMPPolicy.from_pretrained``
    on a Play-BC checkpoint stops here instead of failing on a missing LMP field.

    Raises:
        ValueError: naming the policy's type and the config's type.
    """
    expected = policy_class.config_class
    if isinstance(config, expected):
        return
    got = getattr(config, "type", None) or type(config).__name__
    raise ValueError(
        f"{policy_class.__name__} loads '{policy_class.name}' policies ({expected.__name__}), got a '{got}' "
        f"config ({type(config).__name__}); load a '{got}' checkpoint with "
        f"lerobot.policies.factory.get_policy_class('{got}')"
    )
