"""The firmware's side of the package: the C binding, SIL controllers and HIL on simavr.

Nothing here is imported by the models, sensors or world; the registry loads the C
controllers (``firmware.*``) when it registers the built-ins.
"""
