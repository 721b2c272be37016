// A shared library that is not a simtune plugin (no manifest function).
extern "C" __attribute__((visibility("default"))) int not_a_simtune_plugin() { return 42; }
