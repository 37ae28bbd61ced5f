#!/usr/bin/env bash
# every stage of this pipeline run, in order (the pipeline skips complete ones)
# record (command)
lerobot-play record --output_dir=$OUT/data/human --minutes=32.0 --seed=0 --episode_seconds=60.0 --repo_id=local/human_play
# train_play_bc (command)
lerobot-train --config_path=configs/train_play_bc_cpu.json --dataset.repo_id=local/human_play --dataset.root=$OUT/data/human --dataset.video_backend=pyav --output_dir=$OUT/models/play_bc --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=0 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --num_workers=0
# train_lmp_human_seed0 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human --dataset.root=$OUT/data/human --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human/seed0 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=0 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_seed0_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human/seed0/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human/seed0
# eval_report_human_seed0_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human/seed0/eval_info.json
# eval_human_seed0_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human/seed0/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human/seed0_play
# eval_report_human_seed0_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human/seed0_play/eval_info.json
# train_lmp_human_seed1 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human --dataset.root=$OUT/data/human --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human/seed1 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=1 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_seed1_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human/seed1/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human/seed1
# eval_report_human_seed1_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human/seed1/eval_info.json
# eval_human_seed1_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human/seed1/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human/seed1_play
# eval_report_human_seed1_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human/seed1_play/eval_info.json
# train_lmp_human_seed2 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human --dataset.root=$OUT/data/human --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human/seed2 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=2 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_seed2_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human/seed2/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human/seed2
# eval_report_human_seed2_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human/seed2/eval_info.json
# eval_human_seed2_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human/seed2/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human/seed2_play
# eval_report_human_seed2_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human/seed2_play/eval_info.json
# cloned_0.5h_60s (command)
lerobot-play clone --policy.path=$OUT/models/play_bc/checkpoints/last/pretrained_model --initial_states=$OUT/data/human --output_dir=$OUT/data/cloned_0.5h_60s --hours=0.5 --episode_seconds=60.0 --seed=0 --num_envs=64 --num_workers=1
# merge_human_cloned_0.5h_60s (merge)
lerobot-edit-dataset --new_repo_id=local/human_cloned_0.5h_60s --new_root=$OUT/data/merged/human_cloned_0.5h_60s --operation.type=merge '--operation.repo_ids=['"'"'local/part0'"'"', '"'"'local/part1'"'"']' '--operation.roots=['"'"'$OUT/data/human'"'"', '"'"'$OUT/data/cloned_0.5h_60s/shards/shard-00000'"'"']'
# train_lmp_human_cloned_0.5h_60s_seed0 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human_cloned_0.5h_60s --dataset.root=$OUT/data/merged/human_cloned_0.5h_60s --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human_cloned_0.5h_60s/seed0 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=0 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_cloned_0.5h_60s_seed0_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_cloned_0.5h_60s/seed0/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_cloned_0.5h_60s/seed0
# eval_report_human_cloned_0.5h_60s_seed0_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_cloned_0.5h_60s/seed0/eval_info.json
# eval_human_cloned_0.5h_60s_seed0_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_cloned_0.5h_60s/seed0/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_cloned_0.5h_60s/seed0_play
# eval_report_human_cloned_0.5h_60s_seed0_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_cloned_0.5h_60s/seed0_play/eval_info.json
# train_lmp_human_cloned_0.5h_60s_seed1 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human_cloned_0.5h_60s --dataset.root=$OUT/data/merged/human_cloned_0.5h_60s --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human_cloned_0.5h_60s/seed1 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=1 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_cloned_0.5h_60s_seed1_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_cloned_0.5h_60s/seed1/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_cloned_0.5h_60s/seed1
# eval_report_human_cloned_0.5h_60s_seed1_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_cloned_0.5h_60s/seed1/eval_info.json
# eval_human_cloned_0.5h_60s_seed1_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_cloned_0.5h_60s/seed1/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_cloned_0.5h_60s/seed1_play
# eval_report_human_cloned_0.5h_60s_seed1_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_cloned_0.5h_60s/seed1_play/eval_info.json
# train_lmp_human_cloned_0.5h_60s_seed2 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human_cloned_0.5h_60s --dataset.root=$OUT/data/merged/human_cloned_0.5h_60s --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human_cloned_0.5h_60s/seed2 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=2 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_cloned_0.5h_60s_seed2_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_cloned_0.5h_60s/seed2/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_cloned_0.5h_60s/seed2
# eval_report_human_cloned_0.5h_60s_seed2_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_cloned_0.5h_60s/seed2/eval_info.json
# eval_human_cloned_0.5h_60s_seed2_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_cloned_0.5h_60s/seed2/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_cloned_0.5h_60s/seed2_play
# eval_report_human_cloned_0.5h_60s_seed2_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_cloned_0.5h_60s/seed2_play/eval_info.json
# cloned_2h_60s (command)
lerobot-play clone --policy.path=$OUT/models/play_bc/checkpoints/last/pretrained_model --initial_states=$OUT/data/human --output_dir=$OUT/data/cloned_2h_60s --hours=2.0 --episode_seconds=60.0 --seed=0 --num_envs=64 --num_workers=1
# merge_human_cloned_2h_60s (merge)
lerobot-edit-dataset --new_repo_id=local/human_cloned_2h_60s --new_root=$OUT/data/merged/human_cloned_2h_60s --operation.type=merge '--operation.repo_ids=['"'"'local/part0'"'"', '"'"'local/part1'"'"']' '--operation.roots=['"'"'$OUT/data/human'"'"', '"'"'$OUT/data/cloned_2h_60s/shards/shard-00000'"'"']'
# train_lmp_human_cloned_2h_60s_seed0 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human_cloned_2h_60s --dataset.root=$OUT/data/merged/human_cloned_2h_60s --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human_cloned_2h_60s/seed0 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=0 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_cloned_2h_60s_seed0_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_cloned_2h_60s/seed0/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_cloned_2h_60s/seed0
# eval_report_human_cloned_2h_60s_seed0_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_cloned_2h_60s/seed0/eval_info.json
# eval_human_cloned_2h_60s_seed0_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_cloned_2h_60s/seed0/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_cloned_2h_60s/seed0_play
# eval_report_human_cloned_2h_60s_seed0_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_cloned_2h_60s/seed0_play/eval_info.json
# train_lmp_human_cloned_2h_60s_seed1 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human_cloned_2h_60s --dataset.root=$OUT/data/merged/human_cloned_2h_60s --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human_cloned_2h_60s/seed1 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=1 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_cloned_2h_60s_seed1_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_cloned_2h_60s/seed1/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_cloned_2h_60s/seed1
# eval_report_human_cloned_2h_60s_seed1_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_cloned_2h_60s/seed1/eval_info.json
# eval_human_cloned_2h_60s_seed1_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_cloned_2h_60s/seed1/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_cloned_2h_60s/seed1_play
# eval_report_human_cloned_2h_60s_seed1_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_cloned_2h_60s/seed1_play/eval_info.json
# train_lmp_human_cloned_2h_60s_seed2 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human_cloned_2h_60s --dataset.root=$OUT/data/merged/human_cloned_2h_60s --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human_cloned_2h_60s/seed2 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=2 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_cloned_2h_60s_seed2_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_cloned_2h_60s/seed2/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_cloned_2h_60s/seed2
# eval_report_human_cloned_2h_60s_seed2_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_cloned_2h_60s/seed2/eval_info.json
# eval_human_cloned_2h_60s_seed2_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_cloned_2h_60s/seed2/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_cloned_2h_60s/seed2_play
# eval_report_human_cloned_2h_60s_seed2_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_cloned_2h_60s/seed2_play/eval_info.json
# random_0.5h_60s (command)
lerobot-play random --reference=$OUT/data/human --output_dir=$OUT/data/random_0.5h_60s --hours=0.5 --episode_seconds=60.0 --seed=0 --num_envs=64 --num_workers=1
# merge_human_random_0.5h_60s (merge)
lerobot-edit-dataset --new_repo_id=local/human_random_0.5h_60s --new_root=$OUT/data/merged/human_random_0.5h_60s --operation.type=merge '--operation.repo_ids=['"'"'local/part0'"'"', '"'"'local/part1'"'"']' '--operation.roots=['"'"'$OUT/data/human'"'"', '"'"'$OUT/data/random_0.5h_60s/shards/shard-00000'"'"']'
# train_lmp_human_random_0.5h_60s_seed0 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human_random_0.5h_60s --dataset.root=$OUT/data/merged/human_random_0.5h_60s --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human_random_0.5h_60s/seed0 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=0 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_random_0.5h_60s_seed0_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_random_0.5h_60s/seed0/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_random_0.5h_60s/seed0
# eval_report_human_random_0.5h_60s_seed0_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_random_0.5h_60s/seed0/eval_info.json
# eval_human_random_0.5h_60s_seed0_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_random_0.5h_60s/seed0/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_random_0.5h_60s/seed0_play
# eval_report_human_random_0.5h_60s_seed0_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_random_0.5h_60s/seed0_play/eval_info.json
# train_lmp_human_random_0.5h_60s_seed1 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human_random_0.5h_60s --dataset.root=$OUT/data/merged/human_random_0.5h_60s --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human_random_0.5h_60s/seed1 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=1 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_random_0.5h_60s_seed1_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_random_0.5h_60s/seed1/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_random_0.5h_60s/seed1
# eval_report_human_random_0.5h_60s_seed1_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_random_0.5h_60s/seed1/eval_info.json
# eval_human_random_0.5h_60s_seed1_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_random_0.5h_60s/seed1/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_random_0.5h_60s/seed1_play
# eval_report_human_random_0.5h_60s_seed1_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_random_0.5h_60s/seed1_play/eval_info.json
# train_lmp_human_random_0.5h_60s_seed2 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human_random_0.5h_60s --dataset.root=$OUT/data/merged/human_random_0.5h_60s --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human_random_0.5h_60s/seed2 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=2 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_random_0.5h_60s_seed2_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_random_0.5h_60s/seed2/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_random_0.5h_60s/seed2
# eval_report_human_random_0.5h_60s_seed2_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_random_0.5h_60s/seed2/eval_info.json
# eval_human_random_0.5h_60s_seed2_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_random_0.5h_60s/seed2/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_random_0.5h_60s/seed2_play
# eval_report_human_random_0.5h_60s_seed2_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_random_0.5h_60s/seed2_play/eval_info.json
# random_2h_60s (command)
lerobot-play random --reference=$OUT/data/human --output_dir=$OUT/data/random_2h_60s --hours=2.0 --episode_seconds=60.0 --seed=0 --num_envs=64 --num_workers=1
# merge_human_random_2h_60s (merge)
lerobot-edit-dataset --new_repo_id=local/human_random_2h_60s --new_root=$OUT/data/merged/human_random_2h_60s --operation.type=merge '--operation.repo_ids=['"'"'local/part0'"'"', '"'"'local/part1'"'"']' '--operation.roots=['"'"'$OUT/data/human'"'"', '"'"'$OUT/data/random_2h_60s/shards/shard-00000'"'"']'
# train_lmp_human_random_2h_60s_seed0 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human_random_2h_60s --dataset.root=$OUT/data/merged/human_random_2h_60s --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human_random_2h_60s/seed0 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=0 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_random_2h_60s_seed0_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_random_2h_60s/seed0/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_random_2h_60s/seed0
# eval_report_human_random_2h_60s_seed0_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_random_2h_60s/seed0/eval_info.json
# eval_human_random_2h_60s_seed0_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_random_2h_60s/seed0/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_random_2h_60s/seed0_play
# eval_report_human_random_2h_60s_seed0_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_random_2h_60s/seed0_play/eval_info.json
# train_lmp_human_random_2h_60s_seed1 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human_random_2h_60s --dataset.root=$OUT/data/merged/human_random_2h_60s --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human_random_2h_60s/seed1 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=1 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_random_2h_60s_seed1_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_random_2h_60s/seed1/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_random_2h_60s/seed1
# eval_report_human_random_2h_60s_seed1_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_random_2h_60s/seed1/eval_info.json
# eval_human_random_2h_60s_seed1_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_random_2h_60s/seed1/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_random_2h_60s/seed1_play
# eval_report_human_random_2h_60s_seed1_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_random_2h_60s/seed1_play/eval_info.json
# train_lmp_human_random_2h_60s_seed2 (command)
lerobot-train --config_path=configs/train_lmp_cpu.json --dataset.repo_id=local/human_random_2h_60s --dataset.root=$OUT/data/merged/human_random_2h_60s --dataset.video_backend=pyav --output_dir=$OUT/models/lmp/human_random_2h_60s/seed2 --steps=15000 --batch_size=64 --save_freq=3750 --log_freq=100 --seed=2 --policy.device=cpu --policy.push_to_hub=false --trackio.enable=false --policy.goal_relabelling=attempts_or_window_end --num_workers=0
# eval_human_random_2h_60s_seed2_neutral (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_random_2h_60s/seed2/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_random_2h_60s/seed2
# eval_report_human_random_2h_60s_seed2_neutral (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_random_2h_60s/seed2/eval_info.json
# eval_human_random_2h_60s_seed2_play (command)
python -m lerobot_play.pipeline.eval_cli --render_episodes=0 --policy.path=$OUT/models/lmp/human_random_2h_60s/seed2/checkpoints/last/pretrained_model --env.type=playroom --env.task=all --env.suite=play --env.episode_length=240 --eval.n_episodes=20 --eval.batch_size=5 --eval.use_async_envs=false --policy.device=cpu --seed=1000 --output_dir=$OUT/eval/human_random_2h_60s/seed2_play
# eval_report_human_random_2h_60s_seed2_play (eval_report)
lerobot-play eval-report --eval_info=$OUT/eval/human_random_2h_60s/seed2_play/eval_info.json
# coverage (coverage)
lerobot-play coverage $OUT/data/human $OUT/data/cloned_0.5h_60s/dataset $OUT/data/cloned_2h_60s/dataset $OUT/data/random_0.5h_60s/dataset $OUT/data/random_2h_60s/dataset --output=$OUT/analyses/coverage.png
# analyses (analyses)
lerobot-play pipeline --output_dir=$OUT '(analyses stage)'
# report (report)
lerobot-play pipeline --output_dir=$OUT '(report stage)'
