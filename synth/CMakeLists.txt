# lasyn_synth: statistical modelling and signal processing, on the core and the file formats.
lasyn_library(synth . PUBLIC lasyn_formats)
