"""The study run's own sequence of advance_to targets (AtomizerRun.run: the samples at the
preset's rate, each cut into the ramp's or the run's substeps, the inflow set before each), for
scripts that follow a run's particles step for step without its recorder."""


def advance_like_the_run(run, sim, t_end: float):
    """Advances sim as run.run() would, to t_end [s]; yields (sample, substep, substeps) after each
    advance_to, so that a caller can look at the particles there."""
    rate, k = run.preset.sample_rate, 0
    while sim.time < t_end - 1e-12:
        k += 1
        t_prev = (k - 1) / rate
        subs = run.ramp_substeps if t_prev < run.ramp_time else run.substeps
        for j in range(1, subs + 1):
            run.set_inflow(sim, sim.time)
            sim.advance_to(t_prev + j / (rate * subs))
            yield k, j, subs
