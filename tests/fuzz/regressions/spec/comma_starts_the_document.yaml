, The study of arXiv:2207.04866 (Hajieghrary, Deisenrspec_version: 1
namo