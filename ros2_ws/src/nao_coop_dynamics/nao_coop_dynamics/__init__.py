"""nao-coop dynamics: closed-loop inverse and direct dynamics (issue 4 builds it)."""
