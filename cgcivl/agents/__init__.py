"""One file per method; each exposes a class with pure `init`, `update`, `act` over a state pytree."""
from cgcivl.agents.cgcivl import CGCIVL
from cgcivl.agents.crl import CRL
from cgcivl.agents.gcbc import GCBC
from cgcivl.agents.gciql import GCIQL
from cgcivl.agents.gcivl import GCIVL
from cgcivl.agents.hiql import HIQL
from cgcivl.agents.qrl import QRL
from cgcivl.sampling import BatchSpec

AGENTS = {"gcbc": GCBC, "gcivl": GCIVL, "gciql": GCIQL, "qrl": QRL, "crl": CRL, "hiql": HIQL, "cgcivl": CGCIVL}


def batch_spec(agent) -> BatchSpec:
    """What the sampler must draw for `agent` (CGCIVL asks for extra goal sets)."""
    return BatchSpec.from_hp(agent.hp, getattr(agent, "extra_goals", ()))


def make_agent(method: str, hp: dict, action_dim: int):
    """The agent of `method`, for the cell's resolved hyperparameters `hp`."""
    if method not in AGENTS:
        raise ValueError(f"method {method!r}: allowed {sorted(AGENTS)}")
    return AGENTS[method](hp, action_dim)
