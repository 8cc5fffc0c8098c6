# Snakemake workflow profile for a SLURM cluster (snakemake-executor-plugin-slurm 2.x):
#   snakemake figures --workflow-profile profiles/slurm --config budget=paper
# Render, batch, ground-truth and timing jobs go to GPU nodes with the cuda_ad_rgb
# variant (the timing stage re-times the renders on the hardware that rendered them, on a
# node of its own); the material-id maps go to a CPU node; the tables, plots and target
# rules are `localrules` of the workflow and run on the submitting node. Edit the
# partition names for your site (docs/pipeline.md, "On a SLURM cluster"). The render
# rules' runtime (minutes) and mem_mb are written by
# `python -m localbalance.pipeline.cluster --write`, from measurements: do not edit them.
executor: slurm
jobs: 64
latency-wait: 60
retries: 1
# the jobs' states from squeue, not sacct: the plugin (2.8) takes sacct's state of a job
# that someone cancelled, "CANCELLED by UID", for a running one, and waits for it forever
slurm-status-command: squeue
configfiles:
  - profiles/slurm/cluster.yaml
default-resources:
  slurm_partition: cpu
  runtime: 30
  mem_mb: 4000
set-threads:
  render: 4
  render_batch: 4
  groundtruth: 4
  groundtruth_film: 4
  timing: 4
set-resources:
  render:
    slurm_partition: gpu
    gpu: 1
    runtime: 4372
    mem_mb: 1000
  render_batch:
    slurm_partition: gpu
    gpu: 1
    runtime: 42023
    mem_mb: 140030
  groundtruth:
    slurm_partition: gpu
    gpu: 1
    runtime: 860
    mem_mb: 26112
  groundtruth_film:
    slurm_partition: gpu
    gpu: 1
    runtime: 1968
    mem_mb: 25469
  timing:
    slurm_partition: gpu
    gpu: 1
    runtime: 141088
    mem_mb: 1000
    slurm_extra: "'--exclusive'"
