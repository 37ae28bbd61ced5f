"""Batched policy/random rollouts in the Playroom that write play datasets, sharded over worker processes.

- :mod:`.plan`: which episodes exist, which shard and wave runs each one, and every seed.
- :mod:`.initial_states`: episode start states drawn from a human play dataset and restored in the env.
- :mod:`.arm_ik`: the joint solve that puts the arm at a recorded end-effector pose.
- :mod:`.env_batch`: many ``PlayroomEnv`` stepped in lockstep, unstable ones dropped.
- :mod:`.actors`: what picks the actions of a batch (a Play-BC checkpoint, or random exploration).
- :mod:`.worker`: one shard: waves of episodes -> :class:`~lerobot_play.datasets.writer.PlayDatasetWriter`.
- :mod:`.runner`: the run: worker processes, the progress bar, resuming, and the final merge.
"""
