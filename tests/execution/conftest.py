"""Every engine test here runs twice: on the compiled path (the default) and interpreted."""

from collections.abc import Iterator

import pytest

from taskhier import Engine


@pytest.fixture(autouse=True, params=["compiled", "interpreted"])
def execution_path(request: pytest.FixtureRequest) -> Iterator[str]:
    """Build every Engine of the test compiled, then again interpreted (`compiled=False`)."""
    before = Engine.compiled_by_default
    Engine.compiled_by_default = request.param == "compiled"
    try:
        yield request.param
    finally:
        Engine.compiled_by_default = before
