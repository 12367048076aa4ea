"""Teachers that talk to dialogd: one link over Zenoh, one Teacher protocol, the terminal
teacher for a person."""
