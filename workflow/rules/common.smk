# Configuration checks, paths and the catalogue of figures shared by every rule file.

import re
import shlex
import sys

from snakemake.utils import min_version, validate

min_version("9.0")

validate(config, "../schemas/config.schema.yaml")


def check_budget(name, prof):
    """Stop before any job when a profile's learning budget M*K exceeds its total spp N."""
    learn = max(prof["learn_spp"] + list(prof["shown_learn_spp"].values()))
    iters = max(prof["iterations"] + prof["shown_iterations"])
    if learn * iters > prof["spp"]:
        raise ValueError(
            f"config profiles.{name}: learning budget M*K = {learn}*{iters} = {learn * iters} "
            f"exceeds spp N = {prof['spp']}; allowed: M*K <= spp (lower learn_spp, "
            f"shown_learn_spp or iterations, or raise spp)"
        )


for _name, _prof in config["profiles"].items():
    check_budget(_name, _prof)
if config["convergence_scene"] not in config["scenes"]:
    raise ValueError(
        f"config convergence_scene: {config['convergence_scene']!r} is not rendered; "
        f"allowed: one of scenes {config['scenes']}"
    )

PROFILE = config["profile"]
PROF = config["profiles"][PROFILE]
SCENES = config["scenes"]
RESULTS = f"results/{PROFILE}"
FIGURES = f"figures/{PROFILE}"
LOGS = f"logs/{PROFILE}"
ALPHA_REF = 0.5  # the reference's balance (two strategies); three use 1/3 each
PACKAGE = "src/localbalance"
# The CLI through Snakemake's own interpreter: `.venv/bin/snakemake` works without an
# activated environment (nothing needs `localbalance` on PATH).
LOCALBALANCE = f"{shlex.quote(sys.executable)} -m localbalance"

# Render names: s{strategies}-{learning}[-M{M}-K{K}][-a{alpha0}], alpha0 only when not 0.5.
RENDER_NAME = r"s[23]-(none|(direct|global)-M[0-9]+-K[0-9]+(-a0\.[0-9]+)?)"


def render_name(strategies, learning="none", M=None, K=None, alpha0=ALPHA_REF):
    """Name of one render configuration (the folder under results/PROFILE/renders/SCENE)."""
    if learning == "none":
        return f"s{strategies}-none"
    suffix = "" if alpha0 == ALPHA_REF else f"-a{alpha0}"
    return f"s{strategies}-{learning}-M{M}-K{K}{suffix}"


def parse_render_name(name):
    """CLI arguments of a render name (the inverse of render_name)."""
    m = re.fullmatch(
        r"s(?P<S>[23])-(?P<learning>none|direct|global)"
        r"(?:-M(?P<M>[0-9]+)-K(?P<K>[0-9]+))?(?:-a(?P<a0>0\.[0-9]+))?",
        name,
    )
    if m is None:
        raise ValueError(f"render name {name!r} does not match {RENDER_NAME}")
    S, learning = m["S"], m["learning"]
    args = ["--strategies", S, "--learning", learning]
    if learning == "none":
        args += ["--iterations", "0", "--learn-spp", "0"]
    else:
        args += ["--iterations", m["K"], "--learn-spp", m["M"]]
    if S == "2":
        args += ["--alpha0", m["a0"] or str(ALPHA_REF)]
    else:
        args += ["--weights0", "0.3333333,0.3333333,0.3333334"]
    return " ".join(args)


def render(scene, name):
    """Folder of one render."""
    return f"{RESULTS}/renders/{scene}/{name}"


def groundtruth(scene, kind="global"):
    """Folder of a scene's ground truth: kind 'direct' (max_depth 2) or 'global'."""
    return f"{RESULTS}/groundtruth/{scene}/{kind}"


def shown_learn_spp(scene):
    """M of the figures that show renders (Figs. 6-12): the profile's per-scene value."""
    return PROF["shown_learn_spp"].get(scene, PROF["shown_learn_spp"]["default"])


def curve_renders(scene):
    """Figs. 2-4 (and the bathroom's curves): both modes x every M x every K."""
    return [
        render_name(2, mode, M, K)
        for mode in ("direct", "global")
        for M in PROF["learn_spp"]
        for K in PROF["iterations"]
    ]


def comparison_renders(scene, strategies=2, modes=("direct", "global")):
    """Figs. 6-10: the shown M at each shown K, top row direct, bottom row global."""
    M = shown_learn_spp(scene)
    return [
        render_name(strategies, mode, M, K)
        for mode in modes
        for K in PROF["shown_iterations"]
    ]


def convergence_renders(scene):
    """Fig. 11: global learning from every alpha0 at every K of the profile."""
    M = shown_learn_spp(scene)
    return [
        render_name(2, "global", M, K, a0)
        for a0 in PROF["alpha0"]
        for K in PROF["iterations"]
    ]


def map_renders(scene):
    """Fig. 12: direct and global learning at the largest shown K."""
    K = max(PROF["shown_iterations"])
    return [
        render_name(2, mode, shown_learn_spp(scene), K) for mode in ("direct", "global")
    ]


def figure_catalogue():
    """Every figure of the configured scenes: name -> (slug, kind, scenes, renders per scene).

    The numbers are the supplemental's; fig11 to fig13 go beyond it (convergence video,
    per-pixel efficiency maps, the bathroom's efficiency curves).
    """
    cat = {
        "fig01": ("scenes", "scenes", SCENES, {}),
        "fig05": ("colormap", "colormap", [], {}),
    }
    for fig, scene in (
        ("fig02", "cornell-box"),
        ("fig03", "statue"),
        ("fig04", "cornell-indirect"),
        ("fig13", "bathroom"),
    ):
        if scene in SCENES:
            slug = f"efficiency_{scene.replace('-', '_')}"
            cat[fig] = (slug, "curves", [scene], {scene: curve_renders(scene)})
    for fig, scene in (
        ("fig06", "cornell-box"),
        ("fig07", "statue"),
        ("fig08", "cornell-indirect"),
        ("fig09", "bathroom"),
    ):
        if scene in SCENES:
            slug = f"renders_{scene.replace('-', '_')}"
            cat[fig] = (slug, "comparison", [scene], {scene: comparison_renders(scene)})
    if "bathroom" in SCENES:
        renders = {"bathroom": comparison_renders("bathroom", 3, ("global",))}
        cat["fig10"] = (
            "bathroom_three_strategies",
            "comparison",
            ["bathroom"],
            renders,
        )
    scene = config["convergence_scene"]
    cat["fig11"] = (
        "convergence",
        "convergence",
        [scene],
        {scene: convergence_renders(scene)},
    )
    cat["fig12"] = (
        "efficiency_maps",
        "maps",
        SCENES,
        {s: map_renders(s) for s in SCENES},
    )
    return dict(sorted(cat.items()))


CATALOGUE = figure_catalogue()


def reference_name(renders):
    """The reference of a list of renders: equal weights of their strategy count."""
    return renders[0].split("-")[0] + "-none"


def figure_stem(fig):
    """Path of a figure's files without extension, figures/PROFILE/figNN_slug."""
    return f"{FIGURES}/{fig}_{CATALOGUE[fig][0]}"


def measured(fig):
    """(scene, render name) of every render a figure's table measures, references first."""
    _, _, _, renders = CATALOGUE[fig]
    rows = []
    for scene, names in renders.items():
        rows.append((scene, reference_name(names)))
        rows += [(scene, n) for n in names]
    return rows


def all_renders():
    """Every (scene, render name) of the DAG, without repeats."""
    seen = {}
    for fig in CATALOGUE:
        for row in measured(fig):
            seen.setdefault(row, None)
    return list(seen)


MEASURED_FIGURES = [fig for fig, entry in CATALOGUE.items() if entry[3]]


def measure_rows(rows):
    """Per-row folders of the measure script: render, its reference, its ground truth."""
    return [
        {
            "scene": scene,
            "name": name,
            "render": render(scene, name),
            "reference": render(scene, reference_name([name])),
            "groundtruth": groundtruth(scene),
        }
        for scene, name in rows
    ]


def measure_inputs(rows):
    """Every folder the rows read, once each."""
    folders = {}
    for row in measure_rows(rows):
        for key in ("render", "reference", "groundtruth"):
            folders.setdefault(row[key], None)
    return list(folders)


PLOT_CODE = [f"{PACKAGE}/{m}.py" for m in ("figures", "colormap", "tonemap")]


def figures_of(kind):
    """Wildcard constraint matching the figures of one kind."""
    return "|".join(f for f, entry in CATALOGUE.items() if entry[1] == kind) or "^$"


def figure_files(fig):
    """The files of one figure's target (drawing, data table, GIF)."""
    stem = figure_stem(fig)
    files = [f"{stem}.pdf", f"{stem}.png"]
    if CATALOGUE[fig][3]:
        files += [f"{stem}.csv", f"{stem}.md", f"{stem}.tex"]
    if CATALOGUE[fig][1] == "convergence":
        files.append(f"{stem}.gif")
    return files


def table_files():
    """Every table: Table 1, the validation of every render, each figure's data table."""
    stems = [f"{FIGURES}/table01_materials", f"{FIGURES}/validation"]
    stems += [figure_stem(fig) for fig, entry in CATALOGUE.items() if entry[3]]
    return [f"{stem}{ext}" for stem in stems for ext in (".csv", ".md", ".tex")]


def figure_output(caption):
    """PDF and PNG outputs of a plotting rule; the PNG goes into the HTML report."""
    return {
        "pdf": f"{FIGURES}/{{fig}}_{{slug}}.pdf",
        "png": report(
            f"{FIGURES}/{{fig}}_{{slug}}.png",
            category="Figures",
            subcategory="{fig}",
            caption=f"../report/{caption}.rst",
        ),
    }


def shown_folders(w):
    """Render folders a comparison-style figure draws: each scene's reference first."""
    return [render(scene, name) for scene, name in measured(w.fig)]
