"""Test set-up: offline, CPU-only, throwaway Hugging Face home; set before anything imports the hub."""

import os
import tempfile

_HF_HOME = tempfile.mkdtemp(prefix="lerobot_play_test_hf_home_")
os.environ["HF_HUB_OFFLINE"] = "1"
os.environ["HF_ENDPOINT"] = "http://127.0.0.1:9"  # nothing listens there: a stray call fails fast
os.environ["HF_HOME"] = _HF_HOME
os.environ["HF_LEROBOT_HOME"] = os.path.join(_HF_HOME, "lerobot")
os.environ["HF_HUB_DISABLE_TELEMETRY"] = "1"
os.environ["HF_HUB_DISABLE_XET"] = "1"
os.environ["WANDB_MODE"] = "disabled"
os.environ["CUDA_VISIBLE_DEVICES"] = ""
os.environ.setdefault("MUJOCO_GL", "egl")
