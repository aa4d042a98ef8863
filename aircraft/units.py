"""Unit conversions used only at the JSBSim boundary (JSBSim speaks ft, lbs, kt, slugs)."""

M_PER_FT = 0.3048
M_PER_IN = 0.0254
MPS_PER_KT = 1852.0 / 3600.0
KG_PER_LB = 0.45359237
N_PER_LBF = 4.4482216152605
W_PER_HP = 745.69987158227
G0_MPS2 = 9.80665
PA_PER_PSF = 47.880258888889
