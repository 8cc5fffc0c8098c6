# The claims of the supplemental of Murray et al., "On Learning the Best Local Balancing
# Strategy" (EG 2020 short paper), each decided on the tables of a run by
# localbalance.claims (one row each of figures/{budget}/claims.{csv,md,tex}).
#
# The grammar of this file, each key and what it means: claims.schema.yaml beside it (a
# JSON schema, checked on every load).
#
# A quantity whose key is epsilon_rel gives a row per reading of the cost: per sample
# (epsilon_rel_per_sample, 1/(V·N): the method, free of any clock), timed (epsilon_rel,
# 1/(V·T): this machine's clock) and by rays (epsilon_rel_rays: the rays traced, a cost
# free of the machine). The supplemental's ε are timed, and the by-rays row reads the same
# number; its per-sample values follow from what it prints, ε_rel·T/T_ref at the same N,
# so a claim whose number the supplemental gives only timed (a caption's) has no
# per-sample row (`versions`). A per-sample row is also read at the supplemental's N from
# the run's own phases (its note).
#
# A quantity's K is the supplemental's; where the budget does not render that K, the row
# reads the budget's largest K below it and its note says so, as it does for every
# setting in which the budget differs from what the supplemental states
# (data/supplemental.yaml).

decision:
  # Every verdict uses the interval value ± q·se (se: the standard error over the seeds,
  # or over the pixels of a mask, as the table says), q the one-sided quantile of Student's
  # t at this false-alarm rate with the se's degrees of freedom (the seeds less one; the
  # normal quantile for an error over a mask's pixels). Orderings: `above` holds when the
  # interval lies above the bound, fails when it lies at or below it, and is inconclusive
  # otherwise, or when a quantity has no standard error (a single seed).
  false_alarm_rate: 0.01
  # Sizes: the supplemental's value within a factor `size_factor` either way. The scenes
  # are rebuilt from the supplemental's descriptions and Table 1 (their files could not be
  # obtained): geometry, light sizes and camera differ from the originals, and relative
  # efficiencies depend on them (the indirect Cornell box's light size most of all), while
  # timed values also depend on the hardware (the supplemental timed NVIDIA GPUs). A size
  # therefore gets this wider, stated tolerance, where an ordering gets none beyond its
  # standard error.
  size_factor: 1.25
  # Weights: within `alpha` of the stated value, and the clamp's width (the weights stay
  # in [0.1, 0.9]). The α maps show α as a colour from red (0.1) to green (0.9); a shift of
  # 0.1 is an eighth of that range, the least that a reader of the maps could tell apart.
  alpha: 0.1
  # A weight read back from a float32 EXR differs from the clamp's 0.1 by at most this.
  rounding: 1.0e-6
  # `reaches`: the ratio of a quantity to another above this (our own claims' "reaches")
  reach: 0.95

# The numbers printed under the images of Figs. 6–10 (32768 samples per pixel, learning
# samples included; M = 128, the bathroom's M = 512), by the kind of table that has them
# here: per column ε_rel (%), V and T (s), and the reference's V and T. The per-sample
# value of a column is ε_rel·T/T_ref (ε_rel has 3–4 printed digits, V has 2).
printed:
  renders:
    cornell-box:
      reference: {V: 0.19, T: 296}
      direct: {1: {epsilon_rel: 74.97, V: 0.30, T: 252}, 8: {epsilon_rel: 43.35, V: 0.63, T: 210}, 16: {epsilon_rel: 43.41, V: 0.63, T: 209}}
      global: {1: {epsilon_rel: 116.86, V: 0.16, T: 302}, 8: {epsilon_rel: 126.24, V: 0.15, T: 301}, 16: {epsilon_rel: 127.34, V: 0.15, T: 298}}
    statue:
      reference: {V: 4.26, T: 249}
      direct: {1: {epsilon_rel: 65.24, V: 5.76, T: 283}, 8: {epsilon_rel: 55.12, V: 7.05, T: 273}, 16: {epsilon_rel: 53.10, V: 7.10, T: 281}}
      global: {1: {epsilon_rel: 149.51, V: 3.10, T: 229}, 8: {epsilon_rel: 164.73, V: 2.99, T: 216}, 16: {epsilon_rel: 165.60, V: 2.98, T: 215}}
    cornell-indirect:
      reference: {V: 0.44, T: 229}
      direct: {1: {epsilon_rel: 55.23, V: 0.81, T: 225}, 8: {epsilon_rel: 75.75, V: 0.61, T: 220}, 16: {epsilon_rel: 75.76, V: 0.61, T: 220}}
      global: {1: {epsilon_rel: 164.30, V: 0.24, T: 260}, 8: {epsilon_rel: 205.59, V: 0.18, T: 268}, 16: {epsilon_rel: 201.36, V: 0.18, T: 272}}
    bathroom:
      reference: {V: 4.35, T: 868}
      direct: {1: {epsilon_rel: 89.45, V: 8.87, T: 866}, 8: {epsilon_rel: 81.70, V: 5.11, T: 903}, 16: {epsilon_rel: 85.04, V: 4.87, T: 911}}
      global: {1: {epsilon_rel: 149.69, V: 2.89, T: 872}, 8: {epsilon_rel: 174.77, V: 2.48, T: 867}, 16: {epsilon_rel: 174.60, V: 2.48, T: 870}}
  three_strategies:
    bathroom:
      reference: {V: 5.72, T: 889}
      global: {1: {epsilon_rel: 139.04, V: 4.10, T: 893}, 8: {epsilon_rel: 143.01, V: 4.02, T: 885}, 16: {epsilon_rel: 135.01, V: 4.24, T: 888}}

# Committed runs that measure a departure of the default run from the supplemental (the
# default budget's counts, or one choice of a rebuilt scene), each changing one thing:
# the claims of their scenes (per sample) are also decided on their tables, and a row they
# reproduce names them as its cause. `folder`: in the package (its tables and record,
# run.json: the clean commit it was rendered from and the command that reruns it);
# benchmarks/studies/<name>/ has the run's configuration, the script that records it and
# its README (the question and the answer); `tables`, `names`: the tables it has, and the
# renders (null: every one). A study whose claims take a best of a figure table (the
# captions' "can achieve") also has the per-seed rows of its renders (validation.csv).
studies:
  bathroom_counts:
    what: "at the supplemental's M = 512 and N = 32768"
    folder: data/studies/bathroom_counts
    scenes: [bathroom]
    tables: [renders, three_strategies]
    names: null
    shown_learn_spp: 512
    seeds: 2
  indirect_light:
    what: "with only the reversed light moved to the original box's height (y = 0.98, ours 0.75)"
    folder: data/studies/indirect_light
    scenes: [cornell-indirect]
    tables: [quantities, renders, curves]
    names: null
    shown_learn_spp: 128
    seeds: 3

claims:
  # --- the captions of Figs. 2–4: the best of the curves, over M and K -----------------------
  - claim: "{scene}: global learning can achieve about {supplemental}"
    group: "Captions of Figs. 2–4"
    source: "{figure}, caption"
    versions: [timed, by rays]
    each: {scene: [cornell-box, statue, cornell-indirect]}
    quantity: {table: curves, scene: "{scene}", render: {learning: global}, key: epsilon_rel, best: max}
    rule: size
    supplemental: {cornell-box: 1.30, statue: 1.80, cornell-indirect: 2.00}
  - claim: "{scene}: direct learning (Lu et al., Sbert et al.) achieves only about {supplemental}"
    group: "Captions of Figs. 2–4"
    source: "{figure}, caption"
    versions: [timed, by rays]
    each: {scene: [cornell-box, statue, cornell-indirect]}
    quantity: {table: curves, scene: "{scene}", render: {learning: direct}, key: epsilon_rel, best: max}
    rule: size
    supplemental: {cornell-box: 0.80, statue: 0.90, cornell-indirect: 0.90}
  - claim: "{scene}: direct learning is less efficient than the balance heuristic"
    group: "Captions of Figs. 2–4"
    source: "{figure}, caption"
    versions: [timed, by rays]
    each: {scene: [cornell-box]}
    quantity: {table: curves, scene: "{scene}", render: {learning: direct}, key: epsilon_rel, best: max}
    rule: below
    than: 1.0
    supplemental: {cornell-box: 0.80}

  # --- the numbers of Figs. 6–10 ------------------------------------------------------------
  - claim: "{scene}: V of the reference (α = 0.5), which scales with the rebuilt scene's brightness"
    group: "The numbers of Figs. 6–10"
    source: "{figure}, reference"
    each: {scene: "*"}
    quantity: {table: renders, scene: "{scene}", render: {learning: none}, key: V}
    rule: size
    not_comparable: "the absolute V of a scene rebuilt without the original's brightness, lights or geometry"
  - claim: "{scene}, three strategies: V of the reference (1/3 each), which scales with the scene's brightness"
    group: "The numbers of Figs. 6–10"
    source: "{figure}, reference"
    each: {scene: "*"}
    quantity: {table: three_strategies, scene: "{scene}", render: {learning: none}, key: V}
    rule: size
    not_comparable: "the absolute V of a scene rebuilt without the original's brightness, lights or geometry"
  - claim: "{scene}: ε_rel of {learning} learning, K = {K}"
    group: "The numbers of Figs. 6–10"
    source: "{figure}, {learning} learning"
    each: {scene: "*", learning: [direct, global], K: [1, 8, 16]}
    quantity: {table: renders, scene: "{scene}", render: {learning: "{learning}", K: "{K}"}, key: epsilon_rel}
    rule: size
  - claim: "{scene}, three strategies: ε_rel of global learning, K = {K}"
    group: "The numbers of Figs. 6–10"
    source: "{figure}"
    each: {scene: "*", K: [1, 8, 16]}
    quantity: {table: three_strategies, scene: "{scene}", render: {learning: global, K: "{K}"}, key: epsilon_rel}
    rule: size

  # --- the orderings -------------------------------------------------------------------------
  - claim: "{scene}: global learning above the reference, K = 16"
    group: "Global learning above the reference and above direct learning"
    source: "{figure}; the paper's point"
    each: {scene: "*"}
    quantity: {table: renders, scene: "{scene}", render: {learning: global, K: 16}, key: epsilon_rel}
    rule: above
    than: 1.0
  - claim: "{scene}: global learning above direct learning, K = 16"
    group: "Global learning above the reference and above direct learning"
    source: "{figure}; the paper's point"
    each: {scene: "*"}
    quantity: {table: renders, scene: "{scene}", render: {learning: global, K: 16}, key: epsilon_rel}
    rule: above
    than: {table: renders, scene: "{scene}", render: {learning: direct, K: 16}, key: epsilon_rel}
  - claim: "the largest gain where indirect light dominates ({scene} over the best other scene), K = 16"
    group: "The largest gain where indirect light dominates"
    source: "Figs. 6–9; Section 1 (scene 3)"
    each: {scene: [cornell-indirect]}
    quantity: {table: renders, scene: "{scene}", render: {learning: global, K: 16}, key: epsilon_rel}
    rule: above
    than: {table: renders, scene: "*", exclude: ["{scene}"], render: {learning: global, K: 16}, key: epsilon_rel, best: max}
    premise: "{scene}: indirect illumination dominates (light share)"
  - claim: "{scene}, three strategies: global learning above the reference, K = 16"
    group: "Three strategies on the bathroom"
    source: "{figure}"
    each: {scene: "*"}
    quantity: {table: three_strategies, scene: "{scene}", render: {learning: global, K: 16}, key: epsilon_rel}
    rule: above
    than: 1.0

  # --- the scenes (Section 1), from the ground truths: two readings of "lit by", the share
  # of the image's light that arrives directly, and the share of the surfaces' pixels that
  # receive most of their light directly (the pixels are what the weights are learned for)
  - claim: "{scene}: direct illumination is predominant ({share} share)"
    group: "The scenes"
    source: "Section 1, scene 1"
    each: {scene: [cornell-box], share: [light, pixel]}
    quantity: {table: quantities, scene: "{scene}", render: {name: groundtruth}, key: "direct_{share}_share"}
    rule: above
    than: 0.5
    figure: scenes
  - claim: "{scene}: mainly lit by direct illumination ({share} share)"
    group: "The scenes"
    source: "Section 1, scene 2; Fig. 7, caption"
    each: {scene: [statue], share: [light, pixel]}
    quantity: {table: quantities, scene: "{scene}", render: {name: groundtruth}, key: "direct_{share}_share"}
    rule: above
    than: 0.5
    figure: scenes
  - claim: "{scene}: indirect illumination dominates ({share} share)"
    group: "The scenes"
    source: "Section 1, scene 3"
    each: {scene: [cornell-indirect], share: [light, pixel]}
    quantity: {table: quantities, scene: "{scene}", render: {name: groundtruth}, key: "direct_{share}_share"}
    rule: below
    than: 0.5
    figure: scenes

  # --- the α maps (Fig. 6's caption), on the masks of each scene (claims/quantities.py) -----
  - claim: "{scene}, direct learning: where no light arrives directly, no strategy wins (α stays near 0.5)"
    group: "The α maps (Fig. 6, caption)"
    source: "Fig. 6, caption (top part)"
    each: {scene: "*"}
    stated_for: [cornell-box]
    quantity: {table: quantities, scene: "{scene}", render: {learning: direct, K: 16}, key: alpha_unlit}
    rule: near
    value: 0.5
    by_construction: "direct learning sees no light there, so its derivatives are 0 and α keeps α₀ = 0.5"
    figure: renders
  - claim: "{scene}, direct learning: where light arrives mainly directly, one strategy alone (α at the clamp)"
    group: "The α maps (Fig. 6, caption)"
    source: "Fig. 6, caption (top part)"
    each: {scene: "*"}
    stated_for: [cornell-box]
    quantity: {table: quantities, scene: "{scene}", render: {learning: direct, K: 16}, key: clamp_distance_direct}
    rule: near
    value: 0.0
    figure: renders
  - claim: "{scene}, global learning: where no light arrives directly, BRDF sampling wins (α above 0.5)"
    group: "The α maps (Fig. 6, caption)"
    source: "Fig. 6, caption (bottom part)"
    each: {scene: "*"}
    stated_for: [cornell-box]
    quantity: {table: quantities, scene: "{scene}", render: {learning: global, K: 16}, key: alpha_unlit}
    rule: above
    than: 0.5
    figure: renders
  - claim: "{scene}, global learning: where light arrives mainly indirectly, BRDF sampling wins (α above 0.5)"
    group: "The α maps (Fig. 6, caption)"
    source: "Fig. 6, caption (bottom part)"
    each: {scene: "*"}
    stated_for: [cornell-box]
    quantity: {table: quantities, scene: "{scene}", render: {learning: global, K: 16}, key: alpha_indirect}
    rule: above
    than: 0.5
    figure: renders
  - claim: "{scene}, global learning: where light arrives mainly directly, light sampling wins (α below 0.5)"
    group: "The α maps (Fig. 6, caption)"
    source: "Fig. 6, caption (bottom part)"
    each: {scene: "*"}
    stated_for: [cornell-box]
    quantity: {table: quantities, scene: "{scene}", render: {learning: global, K: 16}, key: alpha_direct}
    rule: below
    than: 0.5
    figure: renders

  # --- convergence and the clamp ---------------------------------------------------------------
  - claim: "{scene}: the learning converges from every α₀ in [0.1, 0.9] (spread of α over α₀ after K = 16)"
    group: "Convergence from every α₀ and the clamp"
    source: "the supplemental's video (introduction)"
    each: {scene: convergence}
    quantity: {table: quantities, scene: "{scene}", render: {learning: global, K: 16}, key: alpha0_spread}
    rule: near
    value: 0.0
    figure: convergence
  - claim: "no learned weight below 0.1 (every scene, render, seed and iteration)"
    group: "Convergence from every α₀ and the clamp"
    source: "Section 3.1; Fig. 5"
    quantity: {table: quantities, scene: "*", render: {strategies: [2, 3]}, key: weight_min, best: min}
    rule: at_least
    value: 0.1
    by_construction: "the learners clamp every weight to [0.1, 0.9] (defaults.W_MIN)"
    figure: colormap

  # --- the artifact's own claims (Figs. 14, 15, 16), under the same rules ---------------------------
  # (the learners' M: the smallest and the largest of the budget's learner_comparison)
  - claim: "{scene}: {learner} at the smallest M reaches Newton at the largest M, K = 16 (weights alone)"
    group: "The artifact's own claims"
    source: "Fig. 15 (ours), panel a"
    each: {scene: "*", learner: [grid-reuse, grid-reuse-pooled]}
    quantity: {table: learners, scene: "{scene}", render: {strategies: [2, 3], learning: global, M: smallest, K: 16, learner: "{learner}"}, key: epsilon_rel_weights}
    rule: reaches
    than: {table: learners, scene: "{scene}", render: {strategies: [2, 3], learning: global, M: largest, K: 16}, key: epsilon_rel_weights}
  - claim: "{scene}: {learner} at the largest M, K = 16 reaches the converged ceiling (weights alone)"
    group: "The artifact's own claims"
    source: "Fig. 15 (ours), panel a"
    each: {scene: "*", learner: [grid-reuse, grid-reuse-pooled]}
    quantity: {table: learners, scene: "{scene}", render: {strategies: [2, 3], learning: global, M: largest, K: 16, learner: "{learner}"}, key: epsilon_rel_weights}
    rule: reaches
    than: {table: learners, scene: "{scene}", render: {strategies: [2, 3], ceiling: true}, key: epsilon_rel_weights}
  - claim: "{scene}: the efficiency objective above the variance objective, K = 16"
    group: "The artifact's own claims"
    source: "Fig. 15 (ours), panel b"
    each: {scene: "*"}
    versions: [timed, by rays]
    quantity: {table: learners, scene: "{scene}", render: {strategies: [2, 3], learning: global, M: largest, K: 16, learner: grid-reuse-pooled, objective: efficiency}, key: epsilon_rel}
    rule: above
    than: {table: learners, scene: "{scene}", render: {strategies: [2, 3], learning: global, M: largest, K: 16, learner: grid-reuse-pooled, objective: variance}, key: epsilon_rel}
  - claim: "{scene}: the control variate beats the best α (the converged ceiling) at the largest M, K = 16 (final render alone)"
    group: "The artifact's own claims"
    source: "Fig. 16 (ours), panel a"
    each: {scene: "*"}
    quantity: {table: control_variate, scene: "{scene}", render: {strategies: [2, 3], learning: global, M: largest, K: 16, learner: newton-cv}, key: epsilon_rel_weights}
    rule: above
    than: {table: control_variate, scene: "{scene}", render: {strategies: [2, 3], ceiling: true}, key: epsilon_rel_weights}
  - claim: "{scene}: the control variate beats the best α at convergence (both at the ceiling's M and K, final render alone)"
    group: "The artifact's own claims"
    source: "Fig. 16 (ours), panel a"
    each: {scene: "*"}
    quantity: {table: control_variate, scene: "{scene}", render: {strategies: [2, 3], ceiling: true, learner: newton-cv}, key: epsilon_rel_weights}
    rule: above
    than: {table: control_variate, scene: "{scene}", render: {strategies: [2, 3], ceiling: true}, key: epsilon_rel_weights}
  - claim: "{scene}: the control variate above the same weights without it, at the largest M, K = 16"
    group: "The artifact's own claims"
    source: "Fig. 16 (ours), panel b"
    each: {scene: "*"}
    versions: [timed, by rays]
    quantity: {table: control_variate, scene: "{scene}", render: {strategies: [2, 3], learning: global, M: largest, K: 16, learner: newton-cv}, key: epsilon_rel}
    rule: above
    than: {table: control_variate, scene: "{scene}", render: {strategies: [2, 3], learning: global, M: largest, K: 16, learner: newton}, key: epsilon_rel}
  - claim: "{scene}: the gain of {learning} learning grows with the film resolution (largest film above smallest, per sample)"
    group: "The artifact's own claims"
    source: "Fig. 14 (ours), the film study"
    each: {scene: "*", learning: [global]}
    quantity: {table: decomposition, scene: "{scene}", render: {learning: "{learning}", film: largest}, key: epsilon_rel_per_sample}
    rule: above
    than: {table: decomposition, scene: "{scene}", render: {learning: "{learning}", film: smallest}, key: epsilon_rel_per_sample}
