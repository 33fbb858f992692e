"""The project's strict YAML loader, for pipeline code (task files, configs, notes).

One loader everywhere: duplicate keys, empty files, a top level that is not a mapping and
malformed YAML are errors naming the file and line. The implementation lives in
:mod:`casadi_models.yamlio` (floor 1, which reads the arm files); import it from here in
pipeline code::

    from pipeline.core.yamlio import YamlFileError, load_yaml
    data = load_yaml("pipeline/toolkit/tasks/x.yaml")   # dict, or YamlFileError
"""
from casadi_models.yamlio import YamlFileError, load_yaml, parse_yaml

__all__ = ["YamlFileError", "load_yaml", "parse_yaml"]
