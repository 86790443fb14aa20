"""The pure pieces of the nodes' runtime: input gates, freshness, the scheme of the next cycle,
log-worthy state changes, joint states by name. Time is always passed in."""
