"""One file per method; each exposes a class with pure `init`, `update`, `act` over a state pytree."""
from cgcivl.agents.gcivl import GCIVL

AGENTS = {"gcivl": GCIVL}


def make_agent(method: str, hp: dict, action_dim: int):
    if method not in AGENTS:
        raise ValueError(f"method {method!r}: allowed {sorted(AGENTS)}")
    return AGENTS[method](hp, action_dim)
