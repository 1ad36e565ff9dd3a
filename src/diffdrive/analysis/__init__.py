"""Control-design analysis of the thesis's Chapter 4, computed with python-control.

Submodules
----------
metrics
    Step-response metrics (2 % settling time, overshoot) and the claim-versus-computed verdict.
inner_loop
    The wheel-speed plant (eqs 3.15, 4.1), the PI-with-filter design (4.2-4.4), Table 4.1.
heading
    The heading loop (eqs 4.9-4.12): margins, step metrics, and a check of eq 4.9.
stability
    Linearised error dynamics of the cartesian (4.32) and posture (4.52) laws.
controllability
    Lie-bracket rank condition (4.15) and the rank loss of the linearisation (4.17).
report
    ``analyze()`` gathers everything as a JSON-serialisable dict; ``format_text()`` renders it.

``import diffdrive.analysis`` does not import python-control (which loads pyplot); each
function imports it when called.
"""

__all__: list[str] = []
