"""sawtooth analysis harness: run the engines (LAMMPS launcher, LAMMPS plugin host, reference
kernel), read their outputs, and drive studies."""
