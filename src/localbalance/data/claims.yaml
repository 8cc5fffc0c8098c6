# The claims of the supplemental of Murray et al., "On Learning the Best Local Balancing
# Strategy" (EG 2020 short paper), each decided on the tables of a run by
# localbalance.pipeline.claims (one row each of figures/{budget}/claims.{csv,md,tex}).
#
# A claim:
#   claim:    its words, with {placeholders} filled in from `each`
#   group:    the heading it is summed up under (docs/summary.md)
#   source:   where the supplemental makes it
#   each:     optional: the claim once per value of each placeholder (scene: "*" = every
#             configured scene that has the table, "convergence" = the convergence figure's
#             scene, or named scenes, those configured; K: the supplemental's iteration counts)
#   quantity: what is read: a table (`curves`, `renders`, `three_strategies`: the scene's
#             figure of that kind in config/config.yaml; `quantities`: the claims' own table of
#             what no figure table has), its `scene`, the `render` (learning: none | direct |
#             global, K: iterations, name, strategies: 2 or 3 or a list; the supplemental's
#             method: Newton on V from α₀ = 0.5 at the scene's shown M), the `key` (a column of
#             the table, `<key>_se` its standard error); `best: max | min` takes the best of
#             every matching row (any M, α₀ or learner; of those with the most seeds) instead;
#             `exclude`: scenes left out of scene "*"
#   rule:     size (≈ the supplemental's value), near (within `alpha` of `value`), above /
#             below (`than`: a number, or a quantity, then the difference is decided) or
#             at_least (`value`, for a quantity without noise)
#   supplemental: the supplemental's value where the `printed` numbers below do not give it
#   figure:   the figure the report links the row to, when it is not the table's
#
# A quantity whose key is epsilon_rel gives two rows: timed (epsilon_rel, 1/(V·T)) and per
# sample (epsilon_rel_per_sample, 1/(V·N)). The supplemental's ε are timed; its per-sample
# values follow from the V it prints, V_reference / V at the same N.
#
# A quantity's K is the supplemental's; where the budget does not render that K, the row
# reads the budget's largest K below it and its note says so, as it does for every
# setting in which the budget differs from the `paper` budget of config/config.yaml (the
# supplemental's own counts).

decision:
  # Every verdict uses the interval value ± z·se (se: the standard error over the seeds,
  # or over the pixels of a mask, as the table says). Orderings: `above` holds when the
  # interval lies above the bound, fails when it lies at or below it, and is inconclusive
  # otherwise, or when a quantity has no standard error (a single seed).
  z: 3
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

# The numbers printed under the images of Figs. 6–10 (32768 samples per pixel, learning
# samples included; M = 128, the bathroom's M = 512), by the kind of table that has them
# here: per column ε_rel (%) and V, and the reference's V.
printed:
  renders:
    cornell-box:
      reference: {V: 0.19}
      direct: {1: {epsilon_rel: 74.97, V: 0.30}, 8: {epsilon_rel: 43.35, V: 0.63}, 16: {epsilon_rel: 43.41, V: 0.63}}
      global: {1: {epsilon_rel: 116.86, V: 0.16}, 8: {epsilon_rel: 126.24, V: 0.15}, 16: {epsilon_rel: 127.34, V: 0.15}}
    statue:
      reference: {V: 4.26}
      direct: {1: {epsilon_rel: 65.24, V: 5.76}, 8: {epsilon_rel: 55.12, V: 7.05}, 16: {epsilon_rel: 53.10, V: 7.10}}
      global: {1: {epsilon_rel: 149.51, V: 3.10}, 8: {epsilon_rel: 164.73, V: 2.99}, 16: {epsilon_rel: 165.60, V: 2.98}}
    cornell-indirect:
      reference: {V: 0.44}
      direct: {1: {epsilon_rel: 55.23, V: 0.81}, 8: {epsilon_rel: 75.75, V: 0.61}, 16: {epsilon_rel: 75.76, V: 0.61}}
      global: {1: {epsilon_rel: 164.30, V: 0.24}, 8: {epsilon_rel: 205.59, V: 0.18}, 16: {epsilon_rel: 201.36, V: 0.18}}
    bathroom:
      reference: {V: 4.35}
      direct: {1: {epsilon_rel: 89.45, V: 8.87}, 8: {epsilon_rel: 81.70, V: 5.11}, 16: {epsilon_rel: 85.04, V: 4.87}}
      global: {1: {epsilon_rel: 149.69, V: 2.89}, 8: {epsilon_rel: 174.77, V: 2.48}, 16: {epsilon_rel: 174.60, V: 2.48}}
  three_strategies:
    bathroom:
      reference: {V: 5.72}
      global: {1: {epsilon_rel: 139.04, V: 4.10}, 8: {epsilon_rel: 143.01, V: 4.02}, 16: {epsilon_rel: 135.01, V: 4.24}}

claims:
  # --- the captions of Figs. 2–4: the best of the curves, over M and K -----------------------
  - claim: "{scene}: global learning can achieve about {supplemental}"
    group: "Captions of Figs. 2–4"
    source: "{figure}, caption"
    each: {scene: [cornell-box, statue, cornell-indirect]}
    quantity: {table: curves, scene: "{scene}", render: {learning: global}, key: epsilon_rel, best: max}
    rule: size
    supplemental: {cornell-box: 1.30, statue: 1.80, cornell-indirect: 2.00}
  - claim: "{scene}: direct learning (Lu et al., Sbert et al.) achieves only about {supplemental}"
    group: "Captions of Figs. 2–4"
    source: "{figure}, caption"
    each: {scene: [cornell-box, statue, cornell-indirect]}
    quantity: {table: curves, scene: "{scene}", render: {learning: direct}, key: epsilon_rel, best: max}
    rule: size
    supplemental: {cornell-box: 0.80, statue: 0.90, cornell-indirect: 0.90}
  - claim: "{scene}: direct learning is less efficient than the balance heuristic"
    group: "Captions of Figs. 2–4"
    source: "{figure}, caption"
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
  - claim: "{scene}, three strategies: V of the reference (1/3 each), which scales with the scene's brightness"
    group: "The numbers of Figs. 6–10"
    source: "{figure}, reference"
    each: {scene: "*"}
    quantity: {table: three_strategies, scene: "{scene}", render: {learning: none}, key: V}
    rule: size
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

  # --- the α maps (Fig. 6's caption), on the masks of each scene (measure/masks.py) ---------
  - claim: "{scene}, direct learning: where no light arrives directly, no strategy wins (α stays near 0.5)"
    group: "The α maps (Fig. 6, caption)"
    source: "Fig. 6, caption (top part)"
    each: {scene: "*"}
    quantity: {table: quantities, scene: "{scene}", render: {learning: direct, K: 16}, key: alpha_unlit}
    rule: near
    value: 0.5
    figure: renders
  - claim: "{scene}, direct learning: where light arrives mainly directly, one strategy alone (α at the clamp)"
    group: "The α maps (Fig. 6, caption)"
    source: "Fig. 6, caption (top part)"
    each: {scene: "*"}
    quantity: {table: quantities, scene: "{scene}", render: {learning: direct, K: 16}, key: clamp_distance_direct}
    rule: near
    value: 0.0
    figure: renders
  - claim: "{scene}, global learning: where no light arrives directly, BRDF sampling wins (α above 0.5)"
    group: "The α maps (Fig. 6, caption)"
    source: "Fig. 6, caption (bottom part)"
    each: {scene: "*"}
    quantity: {table: quantities, scene: "{scene}", render: {learning: global, K: 16}, key: alpha_unlit}
    rule: above
    than: 0.5
    figure: renders
  - claim: "{scene}, global learning: where light arrives mainly indirectly, BRDF sampling wins (α above 0.5)"
    group: "The α maps (Fig. 6, caption)"
    source: "Fig. 6, caption (bottom part)"
    each: {scene: "*"}
    quantity: {table: quantities, scene: "{scene}", render: {learning: global, K: 16}, key: alpha_indirect}
    rule: above
    than: 0.5
    figure: renders
  - claim: "{scene}, global learning: where light arrives mainly directly, light sampling wins (α below 0.5)"
    group: "The α maps (Fig. 6, caption)"
    source: "Fig. 6, caption (bottom part)"
    each: {scene: "*"}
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
    figure: colormap
