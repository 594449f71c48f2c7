"""papers/000 Table I as printed: measured dX (cm) of the models L, R1, E, R2 per pose P1-P12, and (nu_max,
eta_max) per pose. Shared by plot_papers.py and table1_mass_fit.py."""
PAPER = [(11.89, 11.83, 2.08, 0.32), (13.91, 13.90, 2.61, 0.93), (5.86, 5.76, 1.66, 1.72), (5.65, 5.28, 2.71, 2.33),
         (9.05, 8.38, 3.03, 2.49), (9.37, 8.98, 4.25, 3.96), (6.85, 7.35, 3.12, 2.85), (5.63, 5.48, 2.73, 2.65),
         (8.61, 7.82, 1.01, 1.08), (10.40, 10.07, 2.70, 2.05), (9.55, 9.43, 2.21, 1.91), (8.25, 7.95, 1.98, 2.01)]
PAPER_NU_ETA = [(0.004, 0.006), (0.006, 0.008), (0.013, 0.005), (0.020, 0.005), (0.011, 0.005), (0.015, 0.007),
                (0.013, 0.006), (0.013, 0.006), (0.018, 0.008), (0.007, 0.007), (0.007, 0.005), (0.008, 0.005)]
# nu and eta are printed with 3 decimals: a value of ours within half a unit of the last digit agrees.
ROUNDING = 0.0005
