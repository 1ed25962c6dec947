"""bondwave study layer: above ``dem`` (the bonded-disc engine) and ``continuum`` (the FEM twin).

Neither engine imports this package. Its modules are sorted by kind into three folders; a
module imports from its own folder or from a folder listed before it (tools <- paper <-
pipeline), never the other way:

``tools/``      general tools: measurement, estimators, tables, statistics (any bonded column,
                not only Trent's)
  ``runschema``    the run-output schema shared by DEM and FEM runs, and their lengths
  ``estimators/``  the wave-speed estimators (line, resonance, cycle count, time of flight)
  ``modal``        the modal resonance of the linearised column
  ``measure``      measure(): every estimator on one run, DEM or FEM
  ``validity``     rigidity of a bond network: may a speed be reported at all?
  ``moduli``       quasi-static moduli of a built column (model, state)
  ``link``         the homogenised continuum twin of a DEM test (FEM config)
  ``compare``      DEM against FEM against Eq. 3
  ``tables``       tables in CSV and Markdown, numbers formatted for people, mean intervals
  ``stats``        seed statistics: sequential seeds, their coverage, the 1/L extrapolation
  ``htmltable``    tables as small self-contained HTML pages, for the report
``paper/``      the paper study: Trent's (1989) facts and the questions asked of his samples
  ``facts``        Trent's table of facts, figure configs, the Eq. 3 constants
  ``cases``        a case config (alpha, rho, seed) and one DEM run with its modal resonance
  ``calibration``  identification of alpha and rho from the paper's speeds
  ``validation``   calibration and validation speeds from the modes, bootstrap intervals
  ``speed_table``  the paper study's speed table (wave_speeds.csv)
  ``cycle_convention``  which cycle convention fits the paper's absolute times
  ``predictions``  the checks of the paper study, each marked by whether it could have failed
  ``sensitivity``  the unstated choices of the paper
  ``dispersion``   Bloch dispersion of the paper's microstructures
  ``emt``          effective-medium context: moduli and P speed against coordination
  ``material``     the material speed of a microstructure: periodic cells on a size ladder
  ``column_check`` the static column check: body-force compliance speed of a clamped column
  ``legends``      titles and column legends of the paper study's tables
  ``summary``      Markdown summaries of the paper study's JSON results, for the report
  ``size/``        size convergence: when does the column behave as a continuum? (columns,
                   cells, dataset, markdown, mechanisms, figures)
``pipeline/``   the orchestration the workflow (Snakefile, workflow/) calls
  ``sweeps``       sweeps declared in config files: validation and their points
  ``point``        one sweep point: DEM, estimators, moduli, FEM twin, validity
  ``collect``      collected datasets (paper.nc, sweep.nc)
  ``sweep_table``  the sweep table: speed against microstructure per point
  ``figures``      the sweep figures, and the dispersion and effective-medium figures
  ``size``         the size study's jobs: seeds until the target, parts collected
  ``codehash``     content hashes of the code, the workflow's rerun trigger

``cli`` (``python -m study measure|stop``) is the package's command line.
"""
