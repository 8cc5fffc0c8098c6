# Configuration of the pipeline from the scenes to the supplemental's figures and tables.
# Every key is described, with its allowed values and default, in
# workflow/schemas/config.schema.yaml; choose a sample budget with `--config budget=NAME`.

# Sample budget: one of the keys of `budgets` below.
budget: default

# Scenes to render (scenes/<name>/scene.xml, each with an entry in scene_settings);
# figures of a scene left out are skipped.
scenes: [cornell-box, statue, cornell-indirect, bathroom]

# Per scene: the exposure (stops) of its tone mapping in the figures, and the strategy
# count of its renders in the learners' figure (`learner_strategies`, default 2).
# Adding a scene is a folder scenes/<name>/, an entry here and its figures below.
scene_settings:
  cornell-box: {exposure: 0.0}
  statue: {exposure: 0.0}
  cornell-indirect: {exposure: 1.0}
  bathroom: {exposure: 0.0, learner_strategies: 3}

# Every figure, by its name: what it shows (workflow/schemas/config.schema.yaml says what
# each draws) and, for a figure of one scene, its scene. fig01-fig10 are the
# supplemental's numbers; fig11-fig16 go beyond it.
figures:
  fig01: {shows: scenes}
  fig02: {shows: curves, scene: cornell-box}
  fig03: {shows: curves, scene: statue}
  fig04: {shows: curves, scene: cornell-indirect}
  fig05: {shows: colormap}
  fig06: {shows: renders, scene: cornell-box}
  fig07: {shows: renders, scene: statue}
  fig08: {shows: renders, scene: cornell-indirect}
  fig09: {shows: renders, scene: bathroom}
  fig10: {shows: three_strategies, scene: bathroom}
  fig11: {shows: convergence, scene: cornell-box}
  fig12: {shows: maps}
  fig13: {shows: curves, scene: bathroom}
  fig14: {shows: decomposition}
  fig15: {shows: learners}
  fig16: {shows: control_variate}

# The learners' figure (beyond the paper): every learner fed the same learning
# samples, per scene at `learner_strategies` strategies, against the converged ceiling;
# and the efficiency objective of one learner against its variance objective, timed.
# Its sample counts are each budget's `learner_comparison`, and the control variate's
# figure (Newton with and without it) has the same.
learner_comparison:
  learners: [newton, grid, grid-reuse, grid-reuse-pooled, adam]   # newton-pooled too, at will
  objective_learner: grid-reuse-pooled

# The film study of the decomposition figure (beyond the paper): epsilon_rel per sample of both learning modes
# against the film resolution, every film rendered on the same lattice of pixels, each
# against the reference of its own film. Its counts are each budget's `film_study`.
film_study:
  scenes: [statue, cornell-box]

# Mitsuba variant of every render: auto (CUDA where usable, else LLVM), llvm_ad_rgb, cuda_ad_rgb.
variant: auto

# Threads of each render, batch and ground-truth job: `all` (every core of --cores, so
# that no two renders share the machine and each job's own clock is its own), or N, so
# that `--cores C` runs C / N of them at once. benchmarks/render_threads.py measures the
# two side by side. The timing stage takes every core whatever this says.
render_threads: all

# Each render's image mean luminance must agree with the ground truth's within
# z standard errors, z the two-sided normal quantile of this false-alarm rate
# (6.3e-5: |z| < 4; over R renders and seeds, a false failure in about R × 6.3e-5 of the
# runs, R the validation's count in docs/results.md).
validation:
  false_alarm_rate: 6.3e-5

# Per budget: the film (`resolution`, R or WxH) and the lattice of it that is rendered
# (`stride` S: in each SxS block the pixel at (S//2, S//2), so every output is (R/S)^2);
# N = `spp` samples per pixel, learning included; the timing stage's rounds and render
# samples (`timing`, localbalance time); the film study's lattice, films and counts;
# `display`: the lattice of the same film that the pictures are drawn from (its stride,
# N and ground truths), the numbers under them staying those of `stride`'s renders.
budgets:
  # CI: the whole DAG within 2 minutes on 2 cores; tiny lattices, checks plumbing only.
  smoke:
    resolution: 64
    stride: 4
    spp: 64
    max_depth: 5
    groundtruth_spp: 1024
    learn_spp: [4, 8]
    iterations: [1, 2]
    shown_learn_spp: {default: 8}
    shown_iterations: [1, 2]
    # its own N for the learners (M*K + render_spp), as the default budget's, so that CI runs that path too
    learner_comparison: {render_spp: 32, learn_spp: [8], iterations: [1, 2], ceiling: {learn_spp: 16, iterations: 2}}
    film_study: {lattice: 16, films: [16, 32, 64], iterations: 2, seeds: 1}
    timing: {rounds: 2, render_spp: 8, max_rounds: 4, target_se: 0.02}
    # the pictures: a 32^2 lattice of the same film, plumbing only
    display: {stride: 2, spp: 64, groundtruth_spp: 256}
    alpha0: [0.1, 0.5, 0.9]
    seeds: {render: [1], render_others: 1, groundtruth: 1001}
  # `snakemake figures --cores 2`: the whole DAG within 30 minutes on 2 cores. A 32^2
  # lattice of the paper's 512^2 film (so each pixel's footprint is the paper's) and
  # the supplemental's learning counts: M = 128 shown, M*K <= N/4 at K = 16. The learners'
  # figure compares the weights by their V, which 2048 final samples measure
  # (`render_spp`): a learner's series has N = M*K + 2048 at its largest K. The film
  # study's N is 4096, where M*K = N/4.
  default:
    resolution: 512
    stride: 16
    spp: 8192
    max_depth: 6
    groundtruth_spp: 32768
    learn_spp: [32, 128]
    iterations: [1, 2, 4, 8, 16]
    shown_learn_spp: {default: 128}
    shown_iterations: [1, 8, 16]
    # the ceiling leaves N - 6*1024 = 2048 samples to measure its weights
    learner_comparison: {render_spp: 2048, learn_spp: [32, 128], iterations: [1, 8, 16],
                         ceiling: {learn_spp: 1024, iterations: 6}}
    film_study: {lattice: 32, films: [32, 64, 128, 256, 512], spp: 4096, iterations: 8, seeds: 2,
                 groundtruth_spp: 8192}
    # A fixed 15 rounds (14 degrees of freedom for each time ratio's error). A stop at a
    # relative SE target was never reached on 2 cores (every unit ran to its cap); the
    # run's record gives the errors reached (docs/results.md, "The clock").
    timing: {rounds: 15, render_spp: 512}
    # The pictures: a 128^2 lattice of the same film. N = M*K + 512 at the shown M = 128
    # and K = 16, so that the last column's render has 512 samples after its learning;
    # the images include the learning samples. The reference's per-pixel relative
    # standard error at this N, and at the scenes figure's 1024 samples, per scene, is
    # benchmarks/display_noise.json's (its command, commit and machine inside).
    display: {stride: 4, spp: 2560, groundtruth_spp: 1024}
    alpha0: [0.1, 0.3, 0.5, 0.7, 0.9]
    seeds: {render: [1, 2, 3], render_others: 1, groundtruth: 1001}
  # The supplemental's counts, for a GPU (cuda_ad_rgb) or a cluster (profiles/slurm):
  # spp (N), shown_learn_spp (M), shown_iterations (K) are what it states
  # (src/localbalance/data/supplemental.yaml); resolution, max_depth and the other counts
  # (the curves' M and K, ground truths, seeds, timing) are our assumptions. Every pixel
  # of the film (stride 1): no display lattice, its pictures are its renders.
  paper:
    resolution: 512
    stride: 1
    spp: 32768
    max_depth: 8
    groundtruth_spp: 131072
    learn_spp: [32, 64, 128, 256, 512]
    iterations: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]
    shown_learn_spp: {default: 128, bathroom: 512}
    shown_iterations: [1, 8, 16]
    learner_comparison: {learn_spp: [32, 128], iterations: [1, 8, 16], ceiling: {learn_spp: 1024, iterations: 6}}
    film_study: {lattice: 512, films: [512, 1024, 2048], iterations: 8, seeds: 3}
    timing: {rounds: 9, render_spp: 4096, max_rounds: 25, target_se: 0.02}
    alpha0: [0.1, 0.3, 0.5, 0.7, 0.9]
    seeds: {render: [1, 2, 3], render_others: 3, groundtruth: 1001}
