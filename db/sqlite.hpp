#pragma once
// A thin RAII layer over SQLite: a connection, prepared statements with typed binds, and a
// transaction that rolls back unless committed. Errors throw gouge::IoError naming the database.

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace gouge::db {

using Value = std::variant<std::nullptr_t, std::int64_t, double, std::string>;

class Connection;

class Statement {
public:
    Statement(Connection& c, const std::string& sql);
    Statement(const Statement&) = delete;
    Statement& operator=(const Statement&) = delete;
    ~Statement();
    Statement& bind(int index, const Value& v);  // 1-based
    Statement& bind_all(const std::vector<Value>& values);
    bool step();  // true while a row is available
    void run();   // steps to completion
    void reset();
    int columns() const;
    std::string name(int col) const;
    Value value(int col) const;
    double real(int col) const { return sqlite3_column_double(stmt_, col); }
    std::int64_t integer(int col) const { return sqlite3_column_int64(stmt_, col); }
    std::string text(int col) const;
    bool is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }

private:
    Connection& c_;
    sqlite3_stmt* stmt_ = nullptr;
};

class Connection {
public:
    // read_only opens with SQLITE_OPEN_READONLY (for queries); otherwise creates if missing.
    Connection(const std::string& path, bool read_only);
    Connection(const Connection&) = delete;
    Connection& operator=(const Connection&) = delete;
    ~Connection();
    void exec(const std::string& sql);
    sqlite3* handle() { return db_; }
    const std::string& path() const { return path_; }
    [[noreturn]] void fail(const std::string& what) const;

private:
    sqlite3* db_ = nullptr;
    std::string path_;
};

class Transaction {
public:
    explicit Transaction(Connection& c);
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    ~Transaction();
    void commit();

private:
    Connection& c_;
    bool done_ = false;
};

}  // namespace gouge::db
