# colcon defaults for the MARSIS workspace (used by tools/bootstrap.sh).
# Python packages are copied into install/ (tools/bootstrap.sh rebuilds when src/ changes).
build:
  event-handlers: ["console_cohesion-", "desktop_notification-", "status-", "terminal_title-"]
