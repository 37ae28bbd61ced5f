"""The experiment pipeline (Algorithm 1 end to end): ``lerobot-play pipeline``; see docs/pipeline.md."""
