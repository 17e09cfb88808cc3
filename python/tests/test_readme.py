"""The README's "From Python" example shows what it prints: run as a doctest."""

from __future__ import annotations

import doctest

from conftest import ROOT


def test_the_readmes_python_example_prints_what_it_shows():
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## From Python", 1)[1].split("\n## ", 1)[0]
    example = section.split("```python\n", 1)[1].split("```", 1)[0]
    assert example.count(">>>") >= 8
    test = doctest.DocTestParser().get_doctest(example, {}, "README From Python", "README.md", 0)
    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0 and result.attempted >= 8
