# Tuning (NLopt) and identification (Ceres) land here; they see only cost
# functions and the core model, never files.
