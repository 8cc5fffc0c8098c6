# What the supplemental of Murray et al. (EG 2020, "On Learning the Best Local Balancing
# Strategy") states about its own experiment, each fact with the sentence it comes from,
# and what this artifact assumes where the supplemental is silent. The one home of both:
# the claims' notes cite only `stated` as "(supplemental: …)" (tests/claims/test_decide.py checks
# every note against this list), and the `paper` budget of config/config.yaml follows
# `stated` and takes `assumed` for the rest (localbalance.supplemental).

stated:
  N:
    value: 32768
    what: samples per pixel of every render, learning samples included
    where: "Figs. 6–10, captions"
    quote: "the total number of samples to compute the rendered images is 32768 (learning samples included)"
  M:
    value: 128
    what: learning samples per iteration of the figures of Section 3
    where: "Section 3.1; Figs. 6–8, captions"
    quote: "Unless said otherwise the number of learning samples is fixed to 128 per iteration"
  M_bathroom:
    value: 512
    what: learning samples per iteration of the bathroom's figures
    where: "Figs. 9–10, captions"
    quote: "The number of learning samples is set to 512 per iteration"
  K:
    value: [1, 8, 16]
    what: the iteration counts whose renders Figs. 6–10 show
    where: "Figs. 6–10, column headings"
    quote: "1 iteration 8 iterations 16 iterations"
  clamp:
    value: [0.1, 0.9]
    what: every learned α is clamped to this interval
    where: "Section 3.1; Fig. 5, caption"
    quote: "computed α values are clamped between 0.1 and 0.9"
  alpha0:
    value: [0.1, 0.9]
    what: the starting α₀ from which the learning converges
    where: "introduction (the supplemental video)"
    quote: "our approach converges as long as α0 ∈ [0.1,0.9]"
  reference:
    value: "balance heuristic, equal weights (α = 0.5; α = β = 1/3 for three strategies)"
    what: the reference every ε_rel is relative to
    where: "Section 2; Figs. 6–10, column headings"
    quote: "relative to the balance heuristic with equal allocation between light and BRDF samples"
  efficiency:
    value: "1/(V·T), V the image's average per-pixel variance, T the total rendering time"
    what: the efficiency
    where: "Section 2, eq. 1"
    quote: "V [FN ], the average variance of the estimator over the whole image and T [FN ] the total rendering time"
  gpus:
    value: "NVIDIA RTX 2080 (Figs. 2, 4), Titan V (Figs. 3, 6–10)"
    what: the hardware that timed the renders
    where: "Figs. 2–4 and 6–10, captions"
    quote: "These timings were measured using an Nvidia R© RTX 2080 graphics card"
  scenes:
    value: [cornell-box, statue, cornell-indirect, bathroom]
    what: the four test scenes (Lucy is the statue here)
    where: "Section 1"
    quote: "We present our results for four types of scenes"
  three_strategies:
    value: "light, BRDF and uniform sampling"
    what: the strategies of the bathroom's three-strategy figure
    where: "Section 3.2; Fig. 5, caption"
    quote: "a blue color represents an orthogonal sampling strategy (e.g., uniform sampling)"

# Silent in the supplemental: this artifact's choices, with the reason for each (a budget
# key's value is the budget's own, config/config.yaml)
assumed:
  resolution:
    why: >-
      the film study (Fig. 14) measures how ε_rel per sample moves with the film, so the
      choice is shown rather than hidden
  max_depth:
    why: Mitsuba's path depth; the supplemental names no depth or Russian roulette
  geometry:
    value: "scenes/*/ rebuilt from Section 1 and Table 1"
    why: >-
      the scenes' files could not be obtained; geometry, lights and cameras are our own
  timing_hardware:
    value: "the run's own CPU (llvm_ad_rgb) or GPU (cuda_ad_rgb)"
    why: the supplemental timed NVIDIA GPUs; time ratios depend on the hardware
