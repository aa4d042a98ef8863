"""The on-board system: awareness -> supervisor -> replanner. It knows the world only through
sensors, alarms, operator messages and guidance's waypoint arrivals."""
