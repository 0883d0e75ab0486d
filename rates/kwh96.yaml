# coolkit rate set: Katz, Weinberg & Hernquist 1996 (Cen 1992), exactly as published.
# Every coefficient below is KWH96 Table 1 (cooling) or Table 2 (rates);
# the values are confirmed by GIZMO, SWIFT, MP-Gadget (Cen92 option) and
# SPHRAY, which agree with each other (see PHYSICS.md section 1).
name: kwh96
title: Katz, Weinberg & Hernquist 1996 / Cen 1992
reference: Katz, Weinberg & Hernquist 1996, ApJS 105, 19, Tables 1-2 (from Cen 1992, ApJS 78, 341)
default_case: A
compton:
  form: compton.kwh96
  params: {A: 5.41e-36}
  reference: KWH96 eq. 24 (5.41e-36 n_e T (1+z)^4; no -T_CMB term)
processes:
  ci_HI:
    form: collisional_ionization.cen92
    params: {A: 5.85e-11, T_ion: 157809.1}
    T_range: [1.0e4, 1.0e9]
    reference: KWH96 Table 2, Gamma_eH0
  ci_HeI:
    form: collisional_ionization.cen92
    params: {A: 2.38e-11, T_ion: 285335.4}
    T_range: [1.0e4, 1.0e9]
    reference: KWH96 Table 2, Gamma_eHe0
  ci_HeII:
    form: collisional_ionization.cen92
    params: {A: 5.68e-12, T_ion: 631515.0}
    T_range: [1.0e4, 1.0e9]
    reference: KWH96 Table 2, Gamma_eHe+
  rr_HII:
    cases:
      A:
        form: recombination.cen92_radiative
        params: {A: 8.40e-11}
        T_range: [1.0e4, 1.0e9]
        reference: KWH96 Table 2, alpha_H+
  rr_HeII:
    cases:
      A:
        form: recombination.power_law
        params: {A: 1.50e-10, beta: -0.6353}
        T_range: [1.0e4, 1.0e9]
        reference: KWH96 Table 2, alpha_He+
  dr_HeII:
    form: recombination.cen92_dielectronic
    params: {A: 1.90e-3, T0: 4.7e5, B: 0.3, T1: 9.4e4}
    T_range: [1.0e4, 1.0e9]
    reference: KWH96 Table 2, alpha_d
  rr_HeIII:
    cases:
      A:
        form: recombination.cen92_radiative
        params: {A: 3.36e-10}
        T_range: [1.0e4, 1.0e9]
        reference: KWH96 Table 2, alpha_He++
  cool_ci_HI:
    form: collisional_ionization.cen92
    params: {A: 1.27e-21, T_ion: 157809.1}
    T_range: [1.0e4, 1.0e9]
    reference: KWH96 Table 1, collisional ionization H0
  cool_ci_HeI:
    form: collisional_ionization.cen92
    params: {A: 9.38e-22, T_ion: 285335.4}
    T_range: [1.0e4, 1.0e9]
    reference: KWH96 Table 1, collisional ionization He0
  cool_ci_HeII:
    form: collisional_ionization.cen92
    params: {A: 4.95e-22, T_ion: 631515.0}
    T_range: [1.0e4, 1.0e9]
    reference: KWH96 Table 1, collisional ionization He+
  cool_ce_HI:
    form: collisional_excitation.cen92
    params: {A: 7.50e-19, beta: 0.0, T_exc: 118348.0}
    T_range: [1.0e4, 1.0e9]
    reference: KWH96 Table 1, collisional excitation H0 (all n)
  cool_ce_HeII:
    form: collisional_excitation.cen92
    params: {A: 5.54e-17, beta: -0.397, T_exc: 473638.0}
    T_range: [1.0e4, 1.0e9]
    reference: KWH96 Table 1, collisional excitation He+ (n=2)
  cool_rr_HII:
    cases:
      A:
        form: recombination.cen92_radiative
        params: {A: 8.70e-27, T_power: 0.5}
        T_range: [1.0e4, 1.0e9]
        reference: KWH96 Table 1, recombination H+ (8.70e-27 T^1/2 T3^-0.2 / (1 + T6^0.7))
  cool_rr_HeII:
    cases:
      A:
        form: recombination.power_law
        params: {A: 1.55e-26, beta: 0.3647}
        T_range: [1.0e4, 1.0e9]
        reference: KWH96 Table 1, recombination He+
  cool_dr_HeII:
    form: recombination.cen92_dielectronic
    params: {A: 1.24e-13, T0: 4.7e5, B: 0.3, T1: 9.4e4}
    T_range: [1.0e4, 1.0e9]
    reference: KWH96 Table 1, dielectronic recombination He+
  cool_rr_HeIII:
    cases:
      A:
        form: recombination.cen92_radiative
        params: {A: 3.48e-26, T_power: 0.5}
        T_range: [1.0e4, 1.0e9]
        reference: KWH96 Table 1, recombination He++ (3.48e-26 T^1/2 T3^-0.2 / (1 + T6^0.7))
  cool_ff:
    form: bremsstrahlung.kwh96
    params: {A: 1.42e-27}
    T_range: [1.0e4, 1.0e9]
    reference: KWH96 Table 1 and eq. 23 (Gaunt factor), per n_e (n_H+ + n_He+ + 4 n_He++)
