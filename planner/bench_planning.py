"""`skillplan bench planning`: placeholder replaced below."""
