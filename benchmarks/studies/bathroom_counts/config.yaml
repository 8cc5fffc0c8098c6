# Study: the bathroom's Figs. 9-10 at the supplemental's counts (M = 512 per iteration,
# N = 32768 samples per pixel, learning included), on the default budget's 32^2 lattice
# of the 512^2 film, with 2 seeds instead of 3 (to fit beside a default run).
# README.md beside this file gives its question and the answer of the recorded run.
# It overrides the `paper` budget, so that the schema's budget names stay as they are
# (Snakemake merges this file into config/config.yaml key by key), and runs only fig09
# and fig10. Its learners' counts have no render_spp: with one, the DAG does not build
# (a budget without a display lattice draws the renders of its first seed, and the plan
# looks for the learners' under names without their own N); the learners' figure is not
# run here:
#
#   .venv/bin/snakemake fig09 fig10 --cores 2 --configfile config/config.yaml \
#       benchmarks/studies/bathroom_counts/config.yaml --config budget=paper
#
# then `.venv/bin/python benchmarks/studies/bathroom_counts/record.py` copies its tables and record.
scenes: [bathroom]
figures: {fig11: {shows: convergence, scene: bathroom}}
film_study: {scenes: [bathroom]}
budgets:
  paper:
    resolution: 512
    stride: 16
    spp: 32768
    max_depth: 6
    groundtruth_spp: 32768
    learn_spp: [512]
    iterations: [1, 8, 16]
    shown_learn_spp: {default: 512}
    shown_iterations: [1, 8, 16]
    learner_comparison: {learn_spp: [512], iterations: [1], ceiling: {learn_spp: 1024, iterations: 6}}
    film_study: {lattice: 32, films: [512], spp: 4096, iterations: 8, seeds: 1, groundtruth_spp: 8192}
    timing: {rounds: 3, render_spp: 512}
    alpha0: [0.5]
    seeds: {render: [1, 2], render_others: 1, groundtruth: 1001}
