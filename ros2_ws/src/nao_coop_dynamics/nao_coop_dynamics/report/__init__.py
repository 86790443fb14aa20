"""Reports of a study or a run: the HTML report, the rendering, the demo's plot, run series."""
