def continuum_outputs():
    return []
