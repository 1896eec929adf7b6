# A study whose grid file does not exist.
kind: study
grid: no-such-grid.yaml
rank: ../../configs/tiny-rank.yaml
