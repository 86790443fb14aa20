"""What the closed chain can do: screw theory, mobility, the census of the schemes, singularities,
Table 3 and the verdicts."""
