# paper_normalised.yaml ¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡spe¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡¡: clamping|
      kp_min: 2.0
      kp_max: 1.0
      kd_fax: 1.’
      search:
   , name]
seed: -4
plant: {plugin: test.osci     kplla_mi