# A DLC-coated pair with its own friction against uncoated steel, under the same lubricant
# (docs/friction.md). Not part of config/config.yaml: `snakemake -j2 all` does not compute it.
#
#   coatgear check config/examples/dlc_friction.yaml
#   coatgear run dlc steel --configfile config/examples/dlc_friction.yaml -j2
#   coatgear show steel dlc --configfile config/examples/dlc_friction.yaml
#
# Every section not written here takes the schema's defaults: the paper's pair and operating point
# (Xiao et al., Coatings 2020, Tables 1-3; 1500 rpm, 60 N m) and a 55 um coating (Table 2).
dynamics:
  friction:                     # for every case below (config/README.md, dynamics.friction)
    model: xu2007               # Xu, Kahraman, Anderson & Maddock 2007, ASME J. Mech. Des. 129:58-68
    lubricant:
      viscosity_mPa_s: 23.2     # mineral ISO VG 100 gear oil at 70 C (docs/friction.md)
    roughness_um: 0.4           # ground flanks, RMS
    coating_factor: 0.7         # mu of the coated pair / mu of the steel pair under this oil: an
                                # illustration, not a measured value (measure it for your coating and oil)

solver:
  samples_per_mesh_period: 256

cases:
  steel:
    label: "uncoated steel, xu2007"
    coating: {E_GPa: 210.0}     # E_c = E_s: uncoated, so the coating factor does not apply
  dlc:
    label: "DLC, E_c = 420 GPa, xu2007 x 0.7"
    coating: {E_GPa: 420.0}

reference_case: steel
