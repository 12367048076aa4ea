"""dialogd's imperative shell: store, bus, robot client and clock wired around the pure core."""
