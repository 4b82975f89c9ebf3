"""LabelImg-Rel: annotate boxes and <subject, predicate, object> relations in robot scenes."""

__version__ = "0.1.0"
