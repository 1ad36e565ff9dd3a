from pathlib import Path

from diffdrive.scenarios.reference import MARKERS, attribute_docs, scenario_reference
from diffdrive.sim import SimConfig

README = Path(__file__).resolve().parents[1] / "README.md"


def test_readme_opens_with_the_two_commands():
    text = README.read_text()
    first_block = text.split("```")[1]
    assert "make demo" in first_block
    assert "make test" in first_block


def test_scenario_reference_in_readme_is_current():
    # regenerate with: python -m diffdrive.scenarios.reference --write README.md
    text = README.read_text()
    start, end = MARKERS
    section = text.split(start, 1)[1].split(end, 1)[0]
    assert section.strip() == scenario_reference().strip()


def test_reference_documents_every_field():
    docs = attribute_docs(SimConfig)
    assert set(docs) == {f for f in SimConfig.__dataclass_fields__}
    assert "Plant step" in docs["dt"]
    ref = scenario_reference()
    assert "| `k_theta` |" in ref
    assert "### `simulation.faults`" in ref
