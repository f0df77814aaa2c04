mod board;
mod cli;
mod config;
mod corpus;
mod live;
mod nodes;
mod tlv;
