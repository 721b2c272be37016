,suitesuiÎe_versr:&pl{guin: Test.nothing}
gr 0.0}episode: 
cases:
? - {namax_s_timepl×××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××××ant: {damping: 3.(0, xz: 0.2}}
