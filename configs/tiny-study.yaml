# The end-to-end study in seconds (tests, first try): tiny DEM grid -> fit -> tiny ranking.
# Run: propcond study configs/tiny-study.yaml -o out/tiny
kind: study
grid: tiny-grid.yaml    # 4 DEM points (docs/grid.md)
rank: tiny-rank.yaml    # 2 candidates inside the tiny grid's domain
