# Cyclone DDS telemetry (filled by the telemetry issue).
