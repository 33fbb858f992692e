"""Study apple_pick (Guo et al., INMATEH 71, 2023).

Modules: ``analytic_ik`` (closed-form IK of the 6R arm, Eq. 4-9), ``workspace``
(Monte Carlo and dexterous workspace, Fig. 5-6), ``orchard`` (task model and seeded
apples), ``motions`` (via points and quintic picking sequences, Fig. 7-9), ``checks``
(trajectory checks), ``settings``, ``study`` (one function per rule), ``summary``
(summary.json) and ``figures``.
"""
