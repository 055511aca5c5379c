"""Analyses of trained runs: Section 3 value errors per pair class; value maps (Fig. 3, later)."""
from __future__ import annotations

import functools


def in_process_trainer(method: str, hp: dict, data, steps: int, seed: int):
    """A method's agent for `data`, its state initialised at PRNGKey(seed), and `chunk(state, key, data)`:
    `steps` updates of rule `train`'s own update (cgcivl.train.train_chunk), jitted. For analyses that train
    a cell in their own process and read the agent between chunks."""
    import jax

    from cgcivl.agents import batch_spec, make_agent
    from cgcivl.train import train_chunk

    agent = make_agent(method, hp, action_dim=data.actions.shape[-1])
    state = agent.init(jax.random.PRNGKey(seed), data.observations[:1], data.observations[:1])
    return agent, state, jax.jit(functools.partial(train_chunk, agent, batch_spec(agent), steps))
