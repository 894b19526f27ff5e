# Sourced by the studies: CFD_SETS (environment) holds extra assignments for
# every CFD run, e.g. CFD_SETS="cfd.c_eta=0.002 cfd.scheme=ab2" for the leaky
# explicit plate that was the default before cfd.leak = 0.01
# (docs/validation.md's tables say which they used). They land in the array
# cfd_sets as --set pairs.
cfd_sets=()
for x in ${CFD_SETS:-}; do cfd_sets+=(--set "$x"); done
