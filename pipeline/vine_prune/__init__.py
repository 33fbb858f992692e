"""Study vine_prune: Molaei & Ghatrehsamani, AgriEngineering 2022, 'Prubot'.

Modules: ``settings`` (validated config), ``task_space`` (Eq. 2-4), ``indices`` (local and
global translational manipulability and isotropy, Eq. 5-16), ``optimisation`` (Eq. 17-20,
NSGA-II), ``evaluation`` (workspace and cut-point reachability of the 7R Prubot),
``figures`` and ``summary``.
"""
STUDY = "vine_prune"
