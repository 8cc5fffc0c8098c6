# Snakemake workflow profile for a SLURM cluster (snakemake-executor-plugin-slurm 2.x):
#   snakemake figures --workflow-profile profiles/slurm --config budget=paper
# Render, batch, ground-truth and timing jobs go to GPU nodes with the cuda_ad_rgb
# variant (the timing stage re-times the renders on the hardware that rendered them); the
# tables, plots and target rules are `localrules` of the workflow and run on the
# submitting node. Adapt the partition names and limits to your site.
executor: slurm
jobs: 64
latency-wait: 60
retries: 1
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
  material_ids: 2
set-resources:
  render:
    slurm_partition: gpu
    gpu: 1
    runtime: 120
    mem_mb: 16000
  render_batch:
    slurm_partition: gpu
    gpu: 1
    runtime: 480
    mem_mb: 16000
  groundtruth:
    slurm_partition: gpu
    gpu: 1
    runtime: 240
    mem_mb: 16000
  groundtruth_film:
    slurm_partition: gpu
    gpu: 1
    runtime: 240
    mem_mb: 16000
  timing:
    slurm_partition: gpu
    gpu: 1
    runtime: 240
    mem_mb: 16000
  material_ids:
    slurm_partition: gpu
    gpu: 1
    runtime: 10
    mem_mb: 8000
