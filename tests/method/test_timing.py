"""`localbalance time`: the mechanics of the clock as ratios (method.timing), on real render
folders. The speed itself is measured by benchmarks/timing_subsample.py, never asserted here."""

import json
import re
import shutil
import statistics
from pathlib import Path

import pytest

from conftest import CORNELL
from localbalance import cli, host
from localbalance.files.scenes import load_scene
from localbalance.method import run as render
from localbalance.method import timing
from localbalance.defaults import MIN_SPP
from localbalance.vocabulary import Stat, Timed

N, M = 64, 8


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    """Render folders of `localbalance render` (in process): the reference, a global series
    K = 1, 2, a direct run, the same reference at another seed, at another N, of another
    scene file, and a ground truth."""
    root = tmp_path_factory.mktemp("folders")
    other_scene = root / "cornell-copy.xml"
    shutil.copy(CORNELL, other_scene)
    common = ["--resolution", "8"]
    runs = {
        "ref": [CORNELL, "--spp", str(N), "--seed", "1"],
        "global-K{K}": [CORNELL, "--spp", str(N), "--learning", "global", "--iterations", "1,2",
                        "--learn-spp", str(M), "--seed", "1"],
        "direct-K1": [CORNELL, "--spp", str(N), "--learning", "direct", "--iterations", "1",
                      "--learn-spp", str(M), "--seed", "1"],
        "ref-seed2": [CORNELL, "--spp", str(N), "--seed", "2"],
        "ref-N32": [CORNELL, "--spp", "32", "--seed", "1"],
        "other-scene": [str(other_scene), "--spp", str(N), "--seed", "1"],
    }
    for name, args in runs.items():
        assert cli.main(["render", *args, *common, "--out", str(root / name)]) == 0
    assert cli.main(["groundtruth", CORNELL, "--spp", str(N), *common, "--out", str(root / "gt")]) == 0
    return root


def run_time(folders, names, out, *extra):
    return cli.main(["time", str(folders / "ref"), *(str(folders / n) for n in names),
                     "--out", str(out), *extra])


def test_the_report_of_every_folder(folders, tmp_path):
    """Every folder (the reference too) gets its median ratio, its standard error from the
    rounds' spread, its whole-run seconds and the rounds' values; the reference's ratio is
    exactly 1. Caught: ratios taken against the previous round's reference time (the
    rounds' ratios no longer equal T / T_ref of their round); the standard error without the
    median's 1.2533."""
    out = tmp_path / "time.json"
    names = ["global-K1", "global-K2", "direct-K1", "ref-seed2"]
    assert run_time(folders, names, out, "--rounds", "3", "--render-spp", "16") == 0
    report = json.loads(out.read_text())
    assert report[Timed.ROUNDS] == 3 and report[Timed.RENDER_SPP] == 16
    assert report[Timed.REFERENCE] == str(folders / "ref")
    for key in ("variant", "threads", "machine", Timed.STANDARD_ERROR, Timed.ORDER):
        assert key in report, key
    assert {"processor", "cores"} <= set(report["machine"])
    entries = report[Timed.FOLDERS]
    assert list(entries) == [str(folders / n) for n in ["ref", *names]]
    ref = entries[str(folders / "ref")]
    assert ref[Timed.RATIO] == 1.0 and ref[Timed.RATIO_SE] == 0.0
    for name, entry in entries.items():
        T, ratios = entry[Timed.ROUND_SECONDS], entry[Timed.ROUND_RATIOS]
        assert len(T) == len(ratios) == 3 and min(T) > 0
        assert ratios == pytest.approx([t / t_ref for t, t_ref in zip(T, ref[Timed.ROUND_SECONDS])], rel=1e-12)
        assert entry[Timed.RATIO] == pytest.approx(statistics.median(ratios), rel=1e-12)
        assert entry[Timed.RATIO_SE] == pytest.approx(1.2533 * statistics.stdev(ratios) / 3 ** 0.5, rel=1e-4)
        assert entry[Timed.SECONDS] == pytest.approx(statistics.median(T), rel=1e-12)


def test_ks_of_one_series_share_one_learning_run(folders):
    """Folders of one configuration but K form one run with every K; another seed, another
    mode or the reference are runs of their own. Caught: grouping by the whole
    configuration, K included (one learning run per K)."""
    names = ["ref", "global-K1", "global-K2", "direct-K1", "ref-seed2"]
    stats = timing.check_folders(str(folders / "ref"), [str(folders / n) for n in names[1:]])
    plan = timing.group(stats)
    folders_of = [{k: [f.split("/")[-1] for f in fs] for k, fs in s.folders.items()} for s in plan]
    assert folders_of == [{0: ["ref"]}, {1: ["global-K1"], 2: ["global-K2"]}, {1: ["direct-K1"]},
                          {0: ["ref-seed2"]}]
    assert plan[1].config.iterations == 2 and plan[1].ks == [1, 2]
    assert plan[1].config == render.Configuration(learning="global", iterations=2, learn_spp=M, spp=N, seed=1,
                                                  weights0=(0.5, 0.5))


def test_a_reduced_render_is_scaled_to_the_whole_run():
    """A render pass costs a fixed time plus a time per sample: from renders of n samples and
    passes of MIN_SPP samples, the fixed cost and the time per sample are recovered, and
    Clocked gives exactly what a cost of that form gives for the whole render's passes and
    samples; unreduced, nothing is scaled. Caught: scaling by the sample count alone (the
    fixed cost counted N/n times); the fixed cost taken as the MIN_SPP pass's whole time."""
    per_pass, per_sample, learn = 0.01, 0.001, 0.5
    runs = [timing.Clocked(learn=learn * k, render=per_pass + n * per_sample, rendered=n, full=48,
                           pass_time=per_pass + MIN_SPP * per_sample, passes_rendered=1, passes_full=3)
            for k, n in ((1, 16), (2, 8))]
    assert timing.fixed_cost_per_pass(runs) == pytest.approx(per_pass, rel=1e-9)
    for c in runs:
        assert c.per_sample == pytest.approx(per_sample, rel=1e-9)
        assert c.seconds(per_pass) == pytest.approx(c.learn + 3 * per_pass + 48 * per_sample, rel=1e-9)
    whole = timing.Clocked(learn=learn, render=0.25, rendered=48, full=48, pass_time=0.0,
                           passes_rendered=3, passes_full=3)
    assert whole.seconds(per_pass) == learn + 0.25 and timing.fixed_cost_per_pass([whole]) == 0.0


def test_a_round_renders_the_reduced_count_in_the_whole_runs_passes():
    """One round of a series: run_series renders at most render_spp samples per K (the
    learning in full), with the pass counts of the timed and the whole render and one pass
    of MIN_SPP samples timed. Caught: run_series ignoring render_spp (timing the whole render
    while scaling it); the pass counts of another pass size than the run's."""
    scene = load_scene(CORNELL, (8, 8))
    config = render.Configuration(learning="global", iterations=2, learn_spp=M, spp=N, seed=1,
                                  max_wavefront=8 * 8 * 16)
    series = timing.TimedRun(config, {1: ("a",), 2: ("b",)})
    clocked = timing.time_series(scene, series, 16, render.make_integrator(config))
    for k, c in clocked.items():
        assert (c.rendered, c.full, c.passes_rendered) == (16, N - k * M, 1)
        assert c.passes_full == -(-(N - k * M) // 16) and c.pass_time > 0 and c.render > 0
    assert 0 < clocked[1].learn < clocked[2].learn
    reduced = render.run_series(scene, config, [1, 2], progress=False, render_spp=16)
    assert [r.stats[Stat.N_IMAGE] for r in reduced] == [M + 16, 2 * M + 16]
    full = render.run_series(scene, config, [1, 2], progress=False)
    assert [r.stats[Stat.N_IMAGE] for r in full] == [N, N]


@pytest.mark.parametrize("target,rounds", [(1e9, 2), (1e-9, 4)])
def test_rounds_go_on_to_the_target_two_at_a_time(folders, tmp_path, target, rounds):
    """Past --rounds, rounds are added two at a time until every ratio's SE is at most
    --target-se of it, up to --max-rounds: a target any SE meets (10⁹ of the ratio: the
    tiny renders' rounds are noisy on a busy machine) stops at 2, one none meets
    runs to 4, and the report says how many ran and what was asked. Caught: the target's
    test inverted (2 rounds where none meets it, 4 where all do)."""
    out = tmp_path / "time.json"
    assert run_time(folders, ["global-K1", "direct-K1"], out, "--rounds", "2", "--max-rounds", "4",
                    "--target-se", str(target), "--render-spp", "16") == 0
    report = json.loads(out.read_text())
    assert report[Timed.ROUNDS] == rounds and report[Timed.MIN_ROUNDS] == 2
    assert report[Timed.MAX_ROUNDS] == 4 and report[Timed.TARGET_SE] == target
    assert all(len(e[Timed.ROUND_RATIOS]) == rounds for e in report[Timed.FOLDERS].values())


BAD = [
    (["ref-seed2"], ["--rounds", "0"], "--rounds"),
    (["ref-seed2"], ["--rounds", "-1"], "--rounds"),
    (["ref-seed2"], ["--rounds", "1"], "--rounds"),
    (["missing"], ["--rounds", "2"], "missing: not a render folder"),
    (["ref-N32"], ["--rounds", "2"], "spp 32 differs"),
    (["other-scene"], ["--rounds", "2"], "cornell-copy.xml' differs"),
    (["gt"], ["--rounds", "2"], "ground truth"),
    (["ref-seed2"], ["--rounds", "2", "--render-spp", "7"], "--render-spp"),
    (["ref-seed2"], ["--rounds", "4", "--max-rounds", "3", "--target-se", "0.02"], "--max-rounds: must be at least"),
    (["ref-seed2"], ["--rounds", "2", "--max-rounds", "4"], "give both"),
    (["ref-seed2"], ["--rounds", "2", "--max-rounds", "4", "--target-se", "0"], "--target-se"),
]


@pytest.mark.parametrize("names,extra,needle", BAD)
def test_bad_input_one_line_exit_2_nothing_written(folders, tmp_path, capsys, names, extra, needle):
    """Caught: a missing folder raising FileNotFoundError (a traceback); a folder of another
    N or scene timed against the reference as if it were one of its configurations."""
    out = tmp_path / "time.json"
    assert run_time(folders, names, out, *extra) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err, err
    assert not out.exists() and not list(tmp_path.iterdir())


def test_the_reference_must_have_fixed_weights(folders, tmp_path, capsys):
    """Caught: a learned reference accepted (every ratio then relative to a learning run)."""
    out = tmp_path / "time.json"
    assert cli.main(["time", str(folders / "global-K1"), str(folders / "ref"), "--rounds", "2",
                     "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "fixed weights" in err, err
    assert not out.exists()


def test_the_machine_names_the_processors_family():
    """Every report's machine (localbalance.host) names the processor with its family: hosts
    of one model name ran at 1.0 and 1.8 M samples/s. Caught: the model name alone."""
    cpuinfo = Path("/proc/cpuinfo")
    family = re.search(r"^cpu family\s*:\s*(\d+)", cpuinfo.read_text(), re.M) if cpuinfo.exists() else None
    if family is None:
        pytest.skip("no cpu family in /proc/cpuinfo")
    assert f"family {family.group(1)}," in host.machine()["processor"]
