# Per-side motor speed command (CtrlCmd).
DriverNode[] driver
