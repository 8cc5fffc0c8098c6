"""The claims file (localbalance.claims.spec, data/claims.yaml and its schema
data/claims.schema.yaml): its claims resolved for a configuration, and the one-line error
of a bad file."""

from __future__ import annotations

import copy
import dataclasses

import pytest
import yaml

from localbalance.claims import spec
from localbalance.pipeline.plan import build_plan
from localbalance.pipeline.settings import read_config

CONFIG = read_config()
SPEC = spec.load()


def config_for(budget: str) -> dict:
    return {**CONFIG, "budget": budget}


def test_the_claims_file_covers_the_supplemental():
    """Every claim the issue lists is in the file, once per configured scene where it says
    so; ε_rel claims come as per-sample, timed and by-rays rows, a caption's (its number
    timed) as the last two; Fig. 6's α claims, stated for the Cornell box, are the
    artifact's own on the other scenes. Caught: only the timed row of each ε_rel claim
    kept, and `stated_for` ignored (the statue's α rows in Fig. 6's group)."""
    rows = spec.resolve(build_plan(config_for("default")), SPEC)
    text = [c.claim for c in rows]
    assert len(text) == len(set(text))
    groups = {c.group for c in rows}
    for group in ("Captions of Figs. 2–4", "The numbers of Figs. 6–10", "The α maps (Fig. 6, caption)",
                  "Global learning above the reference and above direct learning",
                  "The largest gain where indirect light dominates", "Three strategies on the bathroom",
                  "Convergence from every α₀ and the clamp", "The scenes"):
        assert group in groups, group
    eps = [c for c in rows if c.quantity.key in spec.VERSIONS or c.version]
    assert {c.version for c in eps} == {"timed", "per sample", "by rays"}
    paper = [c for c in eps if c.group != spec.OWN_GROUP]
    assert sum(c.version == "timed" for c in paper) == sum(c.version == "by rays" for c in paper)
    # a caption's number is timed: no per-sample row; Figs. 6–10's numbers convert, so they have one
    assert not any(c.group == "Captions of Figs. 2–4" and c.version == "per sample" for c in rows)
    assert "cornell-box: ε_rel of global learning, K = 16, per sample" in text
    alpha = [c for c in rows if c.quantity.key.startswith("alpha_") and c.quantity.table == "quantities"
             and "α₀" not in c.claim]
    assert {c.quantity.scenes for c in alpha if c.group == "The α maps (Fig. 6, caption)"} == {("cornell-box",)}
    own = [c for c in alpha if c.group == spec.OWN_GROUP]
    assert own and all("stated for cornell-box: ours on this scene" in c.source for c in own)
    # our efficiency objective claims the clock, not the samples (it trades V for rays)
    assert not any("efficiency objective" in c.claim and c.version == "per sample" for c in rows)
    for scene in CONFIG["scenes"]:
        for learning in ("direct", "global"):
            for K in (1, 8, 16):
                assert f"{scene}: ε_rel of {learning} learning, K = {K}, timed" in text
    captions = {c.claim for c in rows if c.group == "Captions of Figs. 2–4" and c.version == "timed"}
    assert {"cornell-box: global learning can achieve about 130 %, timed",
            "statue: global learning can achieve about 180 %, timed",
            "cornell-indirect: direct learning (Lu et al., Sbert et al.) achieves only about 90 %, timed"} <= captions


# --- a bad claims file ------------------------------------------------------------------------

def _load_changed(tmp_path, change) -> None:
    """Load a copy of the claims file with ``change`` made to it."""
    changed = copy.deepcopy(spec.read())
    change(changed)
    path = tmp_path / "claims.yaml"
    path.write_text(yaml.safe_dump(changed, allow_unicode=True))
    spec.load(path)


def _ordering(changed: dict) -> dict:
    """The first claim of an ordering between two quantities ("global learning above direct")."""
    return next(e for e in changed["claims"] if e["rule"] == "above" and isinstance(e["than"], dict))


@pytest.mark.parametrize("change, message", [
    (lambda e: e.update(rule="bigger"), "rule 'bigger'; allowed: size, near"),
    (lambda e: e.update(colour="red"), "unknown keys ['colour']"),
    (lambda e: e.pop("than"), "rules above and below take a than"),
    (lambda e: e["quantity"].update(table="fig06"), "table 'fig06'; allowed: curves"),
    (lambda e: e["quantity"]["render"].update(seed=1), "quantity.render: unknown keys ['seed']"),
])
def test_a_bad_claims_file_names_the_claim_and_what_is_allowed(tmp_path, change, message):
    """Caught: without the check of the rule's name, an unknown rule raised a KeyError that
    names neither the claim nor the rules allowed."""
    with pytest.raises(spec.ClaimError, match=r"claim '\{scene\}: global learning above direct") as e:
        _load_changed(tmp_path, lambda changed: change(_ordering(changed)))
    assert message in str(e.value) and "\n" not in str(e.value)


@pytest.mark.parametrize("change, message", [
    (lambda e: e.update(not_comparable="x", by_construction="y"),
     "either not_comparable or by_construction, not both"),
    (lambda e: e["quantity"].update(key="V") or e.update(versions=["timed"]),
     "only a claim on epsilon_rel has versions"),
    (lambda e: e.update(versions=["timed", "at N"]), "versions[1] 'at N'; allowed: per sample, timed, by rays"),
    (lambda e: e.update(rule="reaches", than=1.0), "rule reaches takes a quantity as than"),
    (lambda e: e.update(rule="size"), "rule size takes neither than nor value"),
    (lambda e: e.update(than="direct"), "than 'direct'; allowed: a number or a quantity"),
    (lambda e: e["quantity"]["render"].update(M="biggest"),
     "quantity.render.M 'biggest'; allowed: a number, or smallest | largest"),
    (lambda e: e["than"].update(best="mean"), "than.best 'mean'; allowed: max, min"),
    (lambda e: e["quantity"].pop("key"), "quantity: needs 'key'"),
])
def test_the_schema_rejects_each_kind_of_bad_claim(tmp_path, change, message):
    """Each rule and combination of keys of the schema, broken once: one line naming the
    claim, where in it and what is allowed. Caught (each tried, then reverted): the schema
    without its not-both branch, or without its versions branch (both files loaded); the
    rule size's branch dropped (a size with a than loaded); `than`'s number branch dropped
    (the word "direct" loaded); an error inside a branch reported by its validator ("than
    1.0; allowed: 1.0 is not of type 'object'") instead of the branch's description; a list
    index written ".1" in place of "[1]"."""
    with pytest.raises(spec.ClaimError, match=r"claim '\{scene\}: global learning above direct") as e:
        _load_changed(tmp_path, lambda changed: change(_ordering(changed)))
    assert message in str(e.value) and "\n" not in str(e.value)


@pytest.mark.parametrize("change, message", [
    (lambda s: s["studies"]["bathroom_counts"].update(tables=["fig09"]),
     "study 'bathroom_counts': tables[0] 'fig09'; allowed: curves, renders"),
    (lambda s: s["studies"]["indirect_light"].pop("seeds"), "study 'indirect_light': needs 'seeds'"),
    (lambda s: s.pop("decision"), "claims.yaml: needs 'decision'"),
    (lambda s: s["decision"].update(alpha="wide"), "decision.alpha 'wide'; allowed: 'wide' is not of type"),
])
def test_a_bad_study_or_setting_names_it(tmp_path, change, message):
    """Outside the claims the error names the study, or the file and the setting. Caught:
    a study's error labelled by the file alone (its name dropped from the label)."""
    with pytest.raises(spec.ClaimError) as e:
        _load_changed(tmp_path, change)
    assert message in str(e.value) and "\n" not in str(e.value)


def test_the_schemas_names_are_the_codes():
    """The names the schema allows are those the code reads: the tables, bests, extremes,
    links and versions. Caught: a `best: mean` added to the schema alone (a claim using it
    would load, then stop the claims rule at BEST["mean"])."""
    defs = spec.schema()["$defs"]
    claim, render = defs["claim"]["properties"], defs["render"]["properties"]
    assert set(defs["table"]["enum"]) == {*spec.FIGURE_TABLES, *spec.KIND_TABLES, "quantities"}
    assert defs["quantity"]["properties"]["best"]["enum"] == list(spec.BEST)
    assert render["film"]["enum"] == render["M"]["anyOf"][1]["enum"] == list(spec.EXTREMES)
    assert claim["figure"]["enum"] == ["renders", *spec.LINKS]
    (key, versions), = spec.VERSIONS.items()
    assert claim["versions"]["items"]["enum"] == [v for v, _ in versions]
    only = next(b for b in defs["claim"]["allOf"] if b.get("if") == {"required": ["versions"]})
    assert only["then"]["properties"]["quantity"]["properties"]["key"]["const"] == key


def test_the_typed_spec_holds_the_files_entries():
    """ClaimsSpec.of: every study's and the decision's fields are the file's, by name (a
    field read into another's place, as a positional slip would, fails here)."""
    raw = spec.read()
    assert dataclasses.asdict(SPEC.decision) == raw["decision"]
    for name, entry in raw["studies"].items():
        study = dataclasses.asdict(SPEC.studies[name])
        assert study.pop("name") == name
        assert study == {k: tuple(v) if isinstance(v, list) else v for k, v in entry.items()}, name
    assert list(SPEC.claims) == raw["claims"] and SPEC.printed == raw["printed"]
