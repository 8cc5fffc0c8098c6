"""One home for each name and default (vocabulary.py, defaults.py, backend.VARIANTS): the
command line, the library, the schema of the pipeline's configuration and a render's
stats.json agree with it.

Each test compares copies that are written apart (the schema is YAML, the help text is
what a user reads); none restates a value it checks."""

import json
import re
import subprocess
import sys
from pathlib import Path

import mitsuba as mi
import numpy as np
import pytest
import yaml

from conftest import CORNELL
from localbalance import backend, cli, defaults, vocabulary
from localbalance.learning.learners import LEARNERS
from localbalance.measure import metrics
from localbalance.method.run import Configuration
from localbalance.pipeline.catalogue import SHOWS
from localbalance.render_spec import RenderSpec

ROOT = Path(__file__).parents[1]
SCHEMA = yaml.safe_load((ROOT / "workflow/schemas/config.schema.yaml").read_text(encoding="utf-8"))
SETTINGS = ("scene_settings", "*")   # a scene's entry (additionalProperties)

# The schema's enums and what each must equal.
ENUMS = {
    ("learner",): list(LEARNERS),
    (*SETTINGS, "learner_strategies"): list(vocabulary.STRATEGIES),
    ("variant",): list(backend.VARIANTS),
    ("budget",): SCHEMA["properties"]["budgets"]["required"],
    ("figures", "*", "shows"): list(SHOWS),
}
# The schema's defaults that a render's option has too: the option's default must be the schema's.
CLI_DEFAULTS = {
    ("budget", "max_depth"): [("render", "--max-depth"), ("groundtruth", "--max-depth")],
    ("budget", "stride"): [("render", "--stride"), ("groundtruth", "--stride")],
    ("variant",): [("render", "--variant"), ("groundtruth", "--variant")],
    (*SETTINGS, "learner_strategies"): [("render", "--strategies")],
}
# The schema's defaults that only the pipeline has, and why.
PIPELINE_ONLY = {
    ("budget",): "which budget runs",
    (*SETTINGS, "exposure"): "the figures' tone mapping",
    ("budget", "alpha0"): "Fig. 11's starting weights",
    ("budget", "seeds"): "the seeds of a budget, as a whole",
    ("budget", "seeds", "render"): "render seeds (the CLI has one --seed a run)",
    ("budget", "seeds", "render_others"): "how many seeds the other renders have",
    ("budget", "seeds", "groundtruth"): "the ground truth's seed, apart from the renders'",
    ("budget", "film_study", "seeds"): "how many seeds the film study's renders have",
    ("render_threads",): "a render job's threads (the CLI's --threads is every core unless given)",
    ("validation",): "the z test, as a whole",
    ("validation", "false_alarm_rate"): "the z test's false-alarm rate",
}


def subschemas(node, path=()):
    """(path, subschema) of every subschema: ``path`` the property and $defs names down to
    it, '*' for a mapping's values (additionalProperties); items and alternatives keep it."""
    yield path, node
    for key, value in node.items():
        if key in ("properties", "$defs"):
            for name, sub in value.items():
                yield from subschemas(sub, path + (name,))
        elif key == "additionalProperties" and isinstance(value, dict):
            yield from subschemas(value, path + ("*",))
        elif key in ("items", "contains"):
            yield from subschemas(value, path)
        elif key in ("oneOf", "anyOf", "allOf"):
            for sub in value:
                yield from subschemas(sub, path)


def test_the_schemas_enums_are_the_vocabularys():
    """Every enum of the schema equals the list it names (learners, strategy counts,
    variants, budgets), and no other enum is there.

    Caught: a learner added to LEARNERS but not to the schema's enum (its name in
    learner_comparison then fails the validation of the pipeline's configuration)."""
    found = {path: node["enum"] for path, node in subschemas(SCHEMA) if "enum" in node}
    assert set(found) == set(ENUMS), f"enums not tied to the vocabulary: {sorted(set(found) ^ set(ENUMS))}"
    for path, enum in found.items():
        assert enum == ENUMS[path], f"{'.'.join(path)}: schema {enum} vs {ENUMS[path]}"


def test_the_schemas_bounds_are_the_defaults_modules():
    """The sample counts' lower bound is defaults.MIN_SPP and 'even' means a multiple of PAIR.

    Caught: the ground truth's minimum lowered to 2 in the schema (a budget of 2 spp passed
    the configuration's validation, to fail in the CLI)."""
    nodes = dict(subschemas(SCHEMA))
    for key in ("spp", "groundtruth_spp"):
        assert nodes["budget", key]["minimum"] == defaults.MIN_SPP, key
    assert nodes["even",]["multipleOf"] == defaults.PAIR


def option_help(text: str) -> dict[str, str]:
    """{option: its help, whitespace collapsed} of an argparse --help text."""
    out, current = {}, None
    for line in text.splitlines():
        m = re.match(r"  (-\S+)", line)
        if m:
            current = m[1].rstrip(",")
            out[current] = line[m.end():]
        elif current and line.startswith("   "):
            out[current] += " " + line
        else:
            current = None
    return {k: " ".join(v.split()) for k, v in out.items()}


@pytest.fixture(scope="module")
def helps():
    """{command: {option: help}} of `localbalance render --help` and `groundtruth --help`."""
    out = {}
    for command in ("render", "groundtruth"):
        proc = subprocess.run([sys.executable, "-m", "localbalance", command, "--help"],
                              capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, proc.stderr
        out[command] = option_help(proc.stdout)
    return out


def parser_defaults(command: str) -> dict[str, object]:
    """{option: its default} of one subcommand's parser (string defaults parsed, as argparse does)."""
    sub = next(a for a in cli.build_parser()._actions if a.dest == "command").choices[command]
    args = vars(sub.parse_args(["scene.xml", "--out", "out"]))
    return {a.option_strings[-1]: args[a.dest] for a in sub._actions
            if a.option_strings and not a.required and a.dest in args}


def test_render_help_and_the_schema_agree_on_every_default(helps):
    """Every default of the schema is a render option's default, shown by --help, or is
    named as the pipeline's own; every option's --help shows its real default.

    Caught: the schema's max_depth default of 8 against the CLI's 6 (and "(default 6)" typed
    into the help apart from the option's default)."""
    defaults_found = {path: node["default"] for path, node in subschemas(SCHEMA) if "default" in node}
    unclassified = set(defaults_found) - set(CLI_DEFAULTS) - set(PIPELINE_ONLY)
    assert not unclassified, f"schema defaults neither a CLI option's nor the pipeline's: {sorted(unclassified)}"
    assert set(CLI_DEFAULTS) | set(PIPELINE_ONLY) <= set(defaults_found), "a listed default left the schema"
    for path, options in CLI_DEFAULTS.items():
        for command, option in options:
            shown = re.search(r"\(default ([^)]+)\)", helps[command][option])
            assert shown, f"{command} {option}: --help shows no default"
            assert shown[1] == str(defaults_found[path]), \
                f"{'.'.join(path)}: schema {defaults_found[path]!r}, `{command} --help` {option} {shown[1]!r}"
            assert parser_defaults(command)[option] == defaults_found[path]
    for command, options in helps.items():
        for option, value in parser_defaults(command).items():
            if value is None or value is False:   # no default shown: required, optional, or a flag
                continue
            shown = re.search(r"\(default ([^)]+)\)", options[option])
            expected = ",".join(map(str, value)) if isinstance(value, tuple) else str(value)
            assert shown and shown[1] == expected, f"{command} {option}: default {value!r}, help {options[option]!r}"


def test_the_clis_defaults_are_the_librarys():
    """`localbalance render SCENE --out DIR` configures what Configuration() does.

    Caught: Configuration's spp default changed alone (the CLI kept 64)."""
    args = cli.build_parser().parse_args(["render", "scene.xml", "--out", "out"])
    assert cli._configuration(RenderSpec.of_namespace(args), args.seed) == Configuration()


def test_every_key_of_stats_json_is_named_in_stat(tmp_path):
    """A learned render's and a ground truth's stats.json hold keys of vocabulary.Stat only,
    and between them every one of its keys.

    Caught: a key written as a literal by the run ("spp_image" misspelt "spp_img"), and a
    Stat entry that nothing writes."""
    keys = {}
    for command, extra in (("render", ["--learning", "global", "--iterations", "1", "--learn-spp", "4"]),
                           ("groundtruth", [])):
        out = tmp_path / command
        proc = subprocess.run([sys.executable, "-m", "localbalance", command, CORNELL, "--out", str(out),
                               "--resolution", "4", "--spp", "8", *extra], capture_output=True, text=True, timeout=300)
        assert proc.returncode == 0, proc.stderr
        keys[command] = set(json.loads((out / "stats.json").read_text()))
        assert keys[command] <= vocabulary.STAT_KEYS, f"{command}: not in Stat: {sorted(keys[command] - vocabulary.STAT_KEYS)}"
    assert keys["render"] | keys["groundtruth"] == vocabulary.STAT_KEYS, \
        f"written by neither: {sorted(vocabulary.STAT_KEYS - keys['render'] - keys['groundtruth'])}"


def test_luminance_is_mitsubas():
    """metrics.luminance (the image means) against mi.luminance (the passes' sums) on random colours.

    Caught: Rec. 709's weights typed in metrics.py rounded to 4 digits (0.2127, 0.7152, 0.0722)."""
    rgb = np.random.default_rng(1).random((1000, 3)) * 10
    theirs = mi.luminance(mi.Color3f(*(mi.Float(c.astype(np.float32)) for c in rgb.T))).numpy()
    np.testing.assert_allclose(metrics.luminance(rgb.astype(np.float32)), theirs, rtol=2e-7, atol=1e-6)
