# The default FORGE study, the main job (`propcond study` with no argument):
# the DEM grid over the candidates' sizes and strengths -> the surrogate fitted
# to it, with its measured error -> every candidate proppant ranked by the
# conductivity it keeps over 20 years at Utah FORGE (DESIGN.md section 5).
# Each stage is cached: a second run with nothing changed runs no DEM and no fit.
# Run: propcond study -o out/forge        (about 15 CPU-minutes on 2 cores from scratch)
kind: study
grid: forge-grid.yaml   # 96 DEM points: 4 sizes x 4 strengths x 2 Weibull moduli x 3 seeds
rank: forge-rank.yaml   # site, schedule, mechanisms and the 20 default candidates (FORGE.md)
