# Configuration of the pipeline from the scenes to the supplemental's figures and tables.
# Every key is described, with its allowed values and default, in
# workflow/schemas/config.schema.yaml; choose a profile with `--config profile=NAME`.

# Sample-count profile: one of the keys of `profiles` below.
profile: default

# Scenes to render (scenes/<name>/scene.xml); figures of a scene left out are skipped.
scenes: [cornell-box, statue, cornell-indirect, bathroom]

# Mitsuba variant of every render: auto (CUDA where usable, else LLVM), llvm_ad_rgb, cuda_ad_rgb.
variant: auto

# Exposure (stops) of each scene's tone mapping in the figures.
exposure:
  cornell-box: 0.0
  statue: 0.0
  cornell-indirect: 1.0
  bathroom: 0.0

# Scene of Fig. 11 (convergence from several alpha0).
convergence_scene: cornell-box

# Each render's image mean luminance must agree with the ground truth's within
# z standard errors, z the two-sided normal quantile of this false-alarm rate
# (6.3e-5: |z| < 4; with 150 renders a false failure in 1 % of the runs).
validation:
  false_alarm_rate: 6.3e-5

profiles:
  # CI: the whole DAG within 5 minutes on 2 cores; tiny images, checks plumbing only.
  smoke:
    resolution: 16
    spp: 64
    max_depth: 5
    groundtruth_spp: 1024
    learn_spp: [4, 8]
    iterations: [1, 2]
    shown_learn_spp: {default: 8}
    shown_iterations: [1, 2]
    alpha0: [0.1, 0.5, 0.9]
    seeds: {render: 1, groundtruth: 1001}
  # `snakemake figures --cores 2`: the whole DAG within 45 minutes on 2 cores.
  default:
    resolution: 96
    spp: 2048
    max_depth: 6
    groundtruth_spp: 16384
    learn_spp: [16, 32]
    iterations: [1, 2, 4, 8, 16]
    shown_learn_spp: {default: 32}
    shown_iterations: [1, 8, 16]
    alpha0: [0.1, 0.3, 0.5, 0.7, 0.9]
    seeds: {render: 1, groundtruth: 1001}
  # The supplemental's counts, for a GPU (cuda_ad_rgb) or a cluster (profiles/slurm).
  paper:
    resolution: 512
    spp: 32768
    max_depth: 8
    groundtruth_spp: 131072
    learn_spp: [32, 64, 128, 256, 512]
    iterations: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16]
    shown_learn_spp: {default: 128, bathroom: 512}
    shown_iterations: [1, 8, 16]
    alpha0: [0.1, 0.3, 0.5, 0.7, 0.9]
    seeds: {render: 1, groundtruth: 1001}
