# Configuration the SLURM workflow profile adds to config/config.yaml (merged under
# any --config given on the command line): render on the GPU nodes with CUDA.
variant: cuda_ad_rgb
