# The four wheel encoders of one feedback frame (DriverEncounterS).
Encounter[] cnt
