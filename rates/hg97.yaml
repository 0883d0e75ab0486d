# coolkit rate set: Hui & Gnedin 1997 fits (Appendix A), read from the scan of
# the paper (PHYSICS.md section 2). lambda_j = 2 T_j^TR / T with
# T_HI^TR = 157807 K, T_HeI^TR = 285335 K, T_HeII^TR = 631515 K.
# HG97 gives case A and case B recombination; case A is the default
# (optically thin IGM, the usual choice for cooling tables).
# HG97 gives no free-free term: it is taken from KWH96 (1.42e-27, eq. 23 Gaunt factor).
# Compton: HG97 quote Peebles (1993); coolkit's general form is that expression.
# HeIII recombination cooling: the published HG97 amplitude is 8 x the HII one;
# hydrogenic scaling beta_Z(T) = Z^3 beta_H(T/Z^2) would give 2 x. Kept as published
# (as Grackle, RABACUS and Dengo compute it); see docs/physics/recombination.rst.
name: hg97
title: Hui & Gnedin 1997
reference: Hui & Gnedin 1997, MNRAS 292, 27, Appendix A
default_case: A
compton:
  form: compton.general
  params: {T_cmb0: 2.7255}
  reference: Peebles 1993 eq. 6.51 as quoted by HG97 (4 sigma_T a T_CMB^4 k_B (T - T_CMB) / (m_e c))
processes:
  ci_HI:
    form: collisional_ionization.hui_gnedin97
    params: {A: 21.11, T_tr: 157807.0, a: -1.089, b: 0.354, c: 0.874, d: 1.101}
    T_range: [1.0e4, 1.0e9]
    reference: HG97 App. A, CI_HI (fit to Lotz 1967, 3%)
  ci_HeI:
    form: collisional_ionization.hui_gnedin97
    params: {A: 32.38, T_tr: 285335.0, a: -1.146, b: 0.416, c: 0.987, d: 1.056}
    T_range: [1.0e4, 1.0e9]
    reference: HG97 App. A, CI_HeI (fit to Lotz 1967, 3%)
  ci_HeII:
    form: collisional_ionization.hui_gnedin97
    params: {A: 19.95, T_tr: 631515.0, a: -1.089, b: 0.553, c: 0.735, d: 1.275}
    T_range: [1.0e4, 1.0e9]
    reference: HG97 App. A, CI_HeII (fit to Lotz 1967, 3%)
  rr_HII:
    cases:
      A:
        form: recombination.hui_gnedin97
        params: {A: 1.269e-13, T_tr: 157807.0, a: 1.503, b: 0.522, c: 0.470, d: 1.923}
        T_range: [3.0, 1.0e9]
        reference: HG97 App. A, RI_HII^A (fit to Ferland et al. 1992, 2%)
      B:
        form: recombination.hui_gnedin97
        params: {A: 2.753e-14, T_tr: 157807.0, a: 1.500, b: 2.740, c: 0.407, d: 2.242}
        T_range: [1.0, 1.0e9]
        reference: HG97 App. A, RI_HII^B (fit to Ferland et al. 1992, 0.7%)
  rr_HeII:
    cases:
      A:
        form: recombination.hui_gnedin97
        params: {A: 3.0e-14, T_tr: 285335.0, a: 0.654, b: 1.0, c: 1.0, d: 0.0}
        T_range: [5.0e3, 5.0e5]
        reference: HG97 App. A, RI_HeII^A (Burgess & Seaton 1960, ~10%)
      B:
        form: recombination.hui_gnedin97
        params: {A: 1.26e-14, T_tr: 285335.0, a: 0.750, b: 1.0, c: 1.0, d: 0.0}
        T_range: [5.0e3, 5.0e5]
        reference: HG97 App. A, RI_HeII^B (Burgess & Seaton 1960, ~10%)
  dr_HeII:
    form: recombination.cen92_dielectronic
    params: {A: 1.90e-3, T0: 473636.25, B: 0.3, T1: 94727.25}
    T_range: [3.0e4, 1.0e6]
    reference: HG97 App. A, DI_HeII (Aldrovandi & Pequignot 1973, ~5%); T0 = 0.75 T_HeII^TR, T1 = 0.15 T_HeII^TR
  rr_HeIII:
    cases:
      A:
        form: recombination.hui_gnedin97
        params: {A: 2.538e-13, T_tr: 631515.0, a: 1.503, b: 0.522, c: 0.470, d: 1.923}
        T_range: [3.0, 1.0e9]
        reference: HG97 App. A, RI_HeIII^A = 2 x 1.269e-13 ...
      B:
        form: recombination.hui_gnedin97
        params: {A: 5.506e-14, T_tr: 631515.0, a: 1.500, b: 2.740, c: 0.407, d: 2.242}
        T_range: [1.0, 1.0e9]
        reference: HG97 App. A, RI_HeIII^B = 2 x 2.753e-14 ...
  cool_ci_HI:
    form: collisional_ionization.hui_gnedin97
    params: {A: 21.11, T_tr: 157807.0, a: -1.089, b: 0.354, c: 0.874, d: 1.101}
    scale_kT: 157807.0
    T_range: [1.0e4, 1.0e9]
    reference: HG97 App. A, CC_HI = k_B T_HI^TR CI_HI
  cool_ci_HeI:
    form: collisional_ionization.hui_gnedin97
    params: {A: 32.38, T_tr: 285335.0, a: -1.146, b: 0.416, c: 0.987, d: 1.056}
    scale_kT: 285335.0
    T_range: [1.0e4, 1.0e9]
    reference: HG97 App. A, CC_HeI = k_B T_HeI^TR CI_HeI
  cool_ci_HeII:
    form: collisional_ionization.hui_gnedin97
    params: {A: 19.95, T_tr: 631515.0, a: -1.089, b: 0.553, c: 0.735, d: 1.275}
    scale_kT: 631515.0
    T_range: [1.0e4, 1.0e9]
    reference: HG97 App. A, CC_HeII = k_B T_HeII^TR CI_HeII
  cool_ce_HI:
    form: collisional_excitation.cen92
    params: {A: 7.5e-19, beta: 0.0, T_exc: 118355.25}
    T_range: [1.0e4, 1.0e9]
    reference: HG97 App. A, EC_HI (Black 1981 + Cen 1992); T_exc = 0.75 T_HI^TR
  cool_ce_HeII:
    form: collisional_excitation.cen92
    params: {A: 5.54e-17, beta: -0.397, T_exc: 473636.25}
    T_range: [1.0e4, 1.0e9]
    reference: HG97 App. A, EC_HeII; T_exc = 0.75 T_HeII^TR
  cool_rr_HII:
    cases:
      A:
        form: recombination.hui_gnedin97
        params: {A: 1.778e-29, T_tr: 157807.0, a: 1.965, b: 0.541, c: 0.502, d: 2.697, T_power: 1.0}
        T_range: [3.0, 1.0e9]
        reference: HG97 App. A, RC_HII^A
      B:
        form: recombination.hui_gnedin97
        params: {A: 3.435e-30, T_tr: 157807.0, a: 1.970, b: 2.250, c: 0.376, d: 3.720, T_power: 1.0}
        T_range: [1.0, 1.0e9]
        reference: HG97 App. A, RC_HII^B
  cool_rr_HeII:
    cases:
      A:
        form: recombination.hui_gnedin97
        params: {A: 3.0e-14, T_tr: 285335.0, a: 0.654, b: 1.0, c: 1.0, d: 0.0, T_power: 1.0}
        scale_kT: 1.0
        T_range: [5.0e3, 5.0e5]
        reference: HG97 App. A, RC_HeII^A = k_B T RI_HeII^A
      B:
        form: recombination.hui_gnedin97
        params: {A: 1.26e-14, T_tr: 285335.0, a: 0.750, b: 1.0, c: 1.0, d: 0.0, T_power: 1.0}
        scale_kT: 1.0
        T_range: [5.0e3, 5.0e5]
        reference: HG97 App. A, RC_HeII^B = k_B T RI_HeII^B
  cool_dr_HeII:
    form: recombination.cen92_dielectronic
    params: {A: 1.90e-3, T0: 473636.25, B: 0.3, T1: 94727.25}
    scale_kT: 473636.25
    T_range: [3.0e4, 1.0e6]
    reference: HG97 App. A, DC_HeII = 0.75 k_B T_HeII^TR DI_HeII
  cool_rr_HeIII:
    cases:
      A:
        form: recombination.hui_gnedin97
        params: {A: 1.4224e-28, T_tr: 631515.0, a: 1.965, b: 0.541, c: 0.502, d: 2.697, T_power: 1.0}
        T_range: [3.0, 1.0e9]
        reference: HG97 App. A, RC_HeIII^A = 8 x 1.778e-29 ...
      B:
        form: recombination.hui_gnedin97
        params: {A: 2.748e-29, T_tr: 631515.0, a: 1.970, b: 2.250, c: 0.376, d: 3.720, T_power: 1.0}
        T_range: [1.0, 1.0e9]
        reference: HG97 App. A, RC_HeIII^B = 8 x 3.435e-30 ...
  cool_ff:
    form: bremsstrahlung.kwh96
    params: {A: 1.42e-27}
    T_range: [1.0e4, 1.0e9]
    reference: not in HG97; KWH96 Table 1 and eq. 23
