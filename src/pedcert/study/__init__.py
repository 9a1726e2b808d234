"""Studies (issue 19): sweeps and ensembles of load-case runs on local processes or Dask."""
