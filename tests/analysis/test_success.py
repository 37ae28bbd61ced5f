"""eval-report: binomial intervals against known values, the table, the chart and bad input."""

import json

import pytest

from lerobot_play.analysis.success import (
    TaskResult,
    binomial_interval,
    clopper_pearson_interval,
    load_eval_info,
    markdown_report,
    wilson_interval,
    write_report,
)


def _eval_info(path, per_task):
    """An eval_info.json in the layout lerobot-eval's eval_policy_all writes."""
    entries = [
        {
            "task_group": "playroom",
            "task_id": tid,
            "metrics": {
                "sum_rewards": [0.0] * len(s),
                "max_rewards": [0.0] * len(s),
                "successes": s,
                "video_paths": [],
            },
        }
        for tid, s in per_task
    ]
    path.write_text(json.dumps({"per_task": entries, "per_group": {}, "overall": {}}))
    return path


def test_wilson_interval_known_values():
    lo, hi = wilson_interval(5, 10)  # textbook: [0.2366, 0.7634]
    assert lo == pytest.approx(0.23659, abs=1e-4) and hi == pytest.approx(0.76341, abs=1e-4)
    lo, hi = wilson_interval(0, 20)
    assert lo == 0.0 and hi == pytest.approx(0.16113, abs=1e-4)


def test_clopper_pearson_known_values():
    assert clopper_pearson_interval(0, 10)[1] == pytest.approx(1 - 0.025 ** (1 / 10), abs=1e-9)
    assert clopper_pearson_interval(10, 10)[0] == pytest.approx(0.025 ** (1 / 10), abs=1e-9)
    lo, hi = clopper_pearson_interval(2, 3)  # R binom.test(2, 3): 0.09429932 0.99159624
    assert lo == pytest.approx(0.0942993, abs=1e-6) and hi == pytest.approx(0.9915962, abs=1e-6)
    lo, hi = clopper_pearson_interval(37, 50)
    w_lo, w_hi = wilson_interval(37, 50)
    assert lo < w_lo < 0.74 < w_hi < hi  # exact interval is the more conservative one here


def test_interval_bad_input():
    with pytest.raises(ValueError, match="successes=4, n=3"):
        wilson_interval(4, 3)
    with pytest.raises(ValueError, match="interval must be one of"):
        binomial_interval(1, 2, "agresti")
    with pytest.raises(ValueError, match="confidence"):
        clopper_pearson_interval(1, 2, confidence=1.0)


def test_table_rows_names_and_average(tmp_path):
    path = _eval_info(tmp_path / "eval_info.json", [(3, [True, False, False, True]), (0, [True] * 4)])
    results = load_eval_info(path)
    assert [r.name for r in results] == [
        "grasp_lift",
        "open_drawer",
    ]  # sorted by task_id, named by TASKS order
    table = markdown_report(results)
    assert "| open_drawer | 3 | 4 | 2 | 50.0 | [15.0, 85.0] |" in table
    assert "| **2-task average** | | 8 | 6 | **75.0** |" in table
    md, png = write_report(path, tmp_path / "out", method="clopper_pearson")
    assert md.read_text().count("| grasp_lift |") == 1 and "Clopper-Pearson" in md.read_text()
    from PIL import Image

    with Image.open(png) as image:
        assert image.format == "PNG" and image.width > 100


def test_average_is_the_mean_of_task_rates():
    results = [TaskResult("g", 0, "a", 10, 10), TaskResult("g", 1, "b", 2, 0)]
    assert "**50.0**" in markdown_report(results)


def test_bad_eval_info_names_the_entry(tmp_path):
    with pytest.raises(ValueError, match="per_task"):
        load_eval_info(_eval_info(tmp_path / "a.json", []))
    with pytest.raises(ValueError, match=r"per_task\[0\] is task_group 'playroom', task_id 22"):
        load_eval_info(_eval_info(tmp_path / "b.json", [(22, [True])]))  # 18-21: chain_2..chain_5
    with pytest.raises(ValueError, match=r"per_task\[1\].metrics.successes"):
        load_eval_info(_eval_info(tmp_path / "c.json", [(0, [True]), (1, [])]))


def test_cli_flags_are_checked(tmp_path):
    from lerobot_play.scripts.eval_report import main

    with pytest.raises(SystemExit, match="no such file"):
        main([f"--eval_info={tmp_path / 'missing.json'}"])
    path = _eval_info(tmp_path / "eval_info.json", [(0, [True])])
    with pytest.raises(SystemExit, match="--interval must be one of"):
        main([f"--eval_info={path}", "--interval=normal"])
    main([f"--eval_info={path}", f"--output_dir={tmp_path / 'rep'}"])
    assert (tmp_path / "rep" / "eval_report.png").is_file()


def test_lerobot_07_groups_are_task_names(tmp_path):
    """LeRobot 0.7 writes one group per Playroom task (task_id 0); 0.6 files index one 'playroom' group."""
    path = tmp_path / "eval_info.json"
    entries = [
        {"task_group": name, "task_id": 0, "metrics": {"successes": s, "sum_rewards": [0.0] * len(s)}}
        for name, s in (("push_red", [True, False]), ("grasp_lift", [False, False]))
    ]
    path.write_text(json.dumps({"per_task": entries, "per_group": {}, "overall": {}}))
    results = load_eval_info(path)
    assert [(r.name, r.task_id, r.successes) for r in results] == [("grasp_lift", 0, 0), ("push_red", 9, 1)]
