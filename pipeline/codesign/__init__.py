"""Study codesign: a user's own arm and task (``codesign.cases`` in config) through the
shared loop: seeded task targets, posture-free reach of each design, NSGA-II over the arm
file's design variables, motions through the chosen design's targets and the FMU check.
Modules: ``settings``, ``study`` (one function per rule), ``summary`` and ``figures``."""
