"""bondwave study layer: above ``dem`` (the bonded-disc engine) and ``continuum`` (the FEM twin).

Neither engine imports this package. One concept per module:

``paper``        Trent's (1989) table of facts, figure configs, acceptance checks
``cases``        a case config (alpha, rho, seed) and one DEM run with its modal resonance
``runschema``    the run-output schema shared by DEM and FEM runs, and their lengths
``estimators``   the wave-speed estimators (resonance, cycle count, time of flight)
``modal``        the modal resonance of the linearised column
``measure``      measure(): every estimator on one run, DEM or FEM
``calibration``  identification of alpha and rho from the paper's speeds
``link``         the homogenised continuum twin of a DEM test (FEM config)
``compare``      DEM against FEM against Eq. 3
``validity``     rigidity of a bond network: may a speed be reported at all?
``sweeps``       sweeps declared in config files: validation and their points
``point``        one sweep point: DEM, estimators, moduli, FEM twin, validity
``collect``      collected datasets (paper.nc, sweep.nc)
``tables``       tables in CSV and Markdown, numbers formatted for people
``figures``      the sweep figures
``sensitivity``  the unstated choices of the paper
"""
