"""What crosses between the world and a robot process, as bytes and back, exactly."""

from hypothesis import given
from hypothesis import strategies as st

from taskhier.domains.soccer.record import Belief
from taskhier.domains.soccer.runtime.wire import belief_from_bytes, belief_to_bytes

FLOATS = st.floats(allow_nan=False, allow_infinity=False)


@given(
    FLOATS,
    FLOATS,
    FLOATS,
    st.sampled_from(["lost", "uncertain", "localised"]),
    st.none() | st.tuples(FLOATS, FLOATS),
)
def test_a_belief_survives_the_round_trip(
    x: float, y: float, theta: float, block: str, ball: tuple[float, float] | None
) -> None:
    belief = Belief(x, y, theta, block, ball)
    assert belief_from_bytes(belief_to_bytes(belief)) == belief
