"""Size convergence: when does the bonded column behave as a continuum?

Columns of the paper's microstructure (``dem.assembly.random_assembly`` at the paper's packing
density, 270 discs per 32 mm at the paper's width) are made at lengths L and widths W, with
contacts off (the paper reports none). Per column:

* ``line_modes`` - the headline: 4 L f of the strongest spectral line of the free-surface velocity
  (``study.tools.modal.line_speed``). The drive is the paper's square pulse with its duration
  scaled with L (the paper runs' pulse at 32 mm), so that the pulse covers the same share of the
  fundamental period at every L: a pulse short against the period loads every odd
  harmonic about equally and the "strongest line" would then be an accident.
* ``modal`` - the effective-mass-weighted band mean (``study.tools.modal.column_speed``), beside.
* ``tof_threshold`` / ``tof_xcorr`` - time of flight of a short half-sine pulse in a
  simulated run (``study.tools.estimators.flight``), from probe bands below the height at which
  the reflection from the free top overlaps the rising pulse. Only for L >= ``tof_min_length``,
  where the pulse is short against the transit time.

The material's speed is c_inf = sqrt(C22 / rho_wave) of doubly periodic cells of the same
generator (``dem.bloch.deposit_cell`` + ``periodic_moduli``; the Bloch k -> 0 P speed). Per
realisation it scatters, so only seed means with intervals are compared. Seeds are drawn
until the 95 % Student-t interval of the mean is within +-``target`` (relative) or a cap is
reached; the achieved half-width is always reported. See docs/size_convergence.md.

Modules (one concept each):

``columns``     the columns: config, modes, the time-of-flight run, one realisation's estimates
``cells``       the periodic cells' c_inf
``dataset``     the study's Dataset, its summary rows and the 1/L extrapolations
``markdown``    the intervals reached and the fits as Markdown
``mechanisms``  the mechanisms of the size effect (size_mechanisms.{nc,md})
``figures``     speed against L and the seed spread

The seed statistics are ``study.tools.stats``; the jobs the workflow runs (seeds until the
target, one column or cell set each, the parts collected) are ``study.pipeline.size``.
"""
